#pragma once
/// @file
/// Number text for ehctl's files.
///
/// Output: every double is written as the *shortest* decimal that reads back to the
/// same double (at most 17 significant digits, printf "%.{p}g" with the smallest p
/// that round-trips). So 163.152 prints as "163.152", not "163.15199999999999", and a
/// value written by ehctl and read back is bit-identical. Between 1 and 1e5 the
/// number is never put in exponent form ("1000", not "1e+03").

#include <string>
#include <string_view>
#include <vector>

namespace ehctl::cli {

/// Shortest round-trip text of `x` ("nan", "inf", "-inf" for non-finite values).
std::string format_double(double x);

/// As format_double, but always a YAML float or int that both YAML 1.1 (PyYAML) and
/// 1.2 readers take as a number: "2.0e+06" rather than "2e+06"; ".nan", ".inf".
std::string format_yaml_number(double x);

/// Strict parse of a whole string as a double (surrounding blanks allowed; "nan",
/// "inf" and YAML's ".nan", ".inf" accepted, so that the caller can say "not finite"
/// rather than "not a number"). Returns false when the text is not a number.
bool parse_double(std::string_view text, double& out);

/// `text` without leading and trailing blanks (spaces, tabs, CR).
std::string_view trim(std::string_view text);

/// The items with `separator` between them ("a, b, c").
std::string join(const std::vector<std::string>& items, const char* separator);

}  // namespace ehctl::cli
