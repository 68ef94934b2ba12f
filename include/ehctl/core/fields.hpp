#pragma once
/// @file
/// Field lists: each parameter struct names its fields once, with unit and source, and
/// everything that walks a parameter set — the scalar cast `cast<float>()`, the
/// command-line tool's YAML schema, its `ehctl params` printout — is built on that list
/// (the name–value visitor pattern of Drake's `common/name_value.h`).
///
/// A struct lists its fields in a static member template that takes the object as
/// `Self&` (so one list serves const and mutable visits):
///
/// @code
///   template <class Self, class Visitor>
///   static void visit_fields(Self& self, Visitor& v) {
///     EHCTL_FIELD(v, self, f_c, "Coulomb level", "N", "paper B Table 2");
///     v.section("positive", "used for v > 0", self.positive);
///   }
/// @endcode
///
/// A visitor has `operator()(const FieldInfo&, X&)` for the leaves (X: a floating-point
/// scalar, int, bool or an enum with `enum_names()`), and
/// `section(name, comment, sub, hidden = nullptr)` for a nested struct with its own
/// list; `name` "" puts the nested fields at the parent's level, `hidden` is a
/// nullptr-terminated list of the nested leaf names the parent sets itself (they are not
/// parameter-file keys there), or `kAllHidden`.
///
/// Nothing here allocates or throws; the string side lives in the host code.

#include <cstring>
#include <type_traits>

namespace ehctl {

/// Where a field's value comes from.
enum class FieldRole : unsigned char {
  kParameter,  ///< a parameter: a key of the parameter file
  kDerived,    ///< set by the owner (from the plant model, the command line or the loop)
};

/// What a field list says about one field; every string is a literal.
struct FieldInfo {
  const char* name;    ///< key below the struct's section; may be dotted ("spring.contact")
  const char* what;    ///< what the value is
  const char* unit;    ///< SI unit, "-" if dimensionless
  const char* source;  ///< where the default comes from ("" if `what` says it)
  FieldRole role = FieldRole::kParameter;
};

/// Names of an enum's values, indexed by the underlying value 0..count-1. Provide
/// `constexpr EnumNames enum_names(E)` next to an enum E (found by argument lookup).
struct EnumNames {
  const char* const* names;
  int count;
};

/// `hidden` argument of `section()`: every leaf of the section is derived.
inline constexpr const char* kAllHidden[] = {"*", nullptr};

/// True when `name` is in the nullptr-terminated list `hidden` (or the list is kAllHidden).
inline bool is_hidden(const char* const* hidden, const char* name) {
  if (hidden == nullptr) return false;
  for (; *hidden != nullptr; ++hidden)
    if (std::strcmp(*hidden, "*") == 0 || std::strcmp(*hidden, name) == 0) return true;
  return false;
}

namespace fields_detail {

// Assigns the leaf with index `target` of the visited struct to `*out` (a leaf of the
// same position in a struct of the same shape).
template <class Out>
struct AssignNth {
  Out* out;
  int target;
  int index = 0;
  template <class X>
  void operator()(const FieldInfo&, const X& value) {
    if (index++ != target) return;
    if constexpr (std::is_floating_point_v<X> && std::is_floating_point_v<Out>) {
      *out = static_cast<Out>(value);
    } else if constexpr (std::is_same_v<X, Out>) {
      *out = value;
    }
  }
  template <class Sub>
  void section(const char*, const char*, const Sub& sub, const char* const* = nullptr) {
    std::remove_const_t<Sub>::visit_fields(sub, *this);
  }
};

template <class Src>
struct CopyFrom {
  const Src* src;
  int index = 0;
  template <class X>
  void operator()(const FieldInfo&, X& value) {
    AssignNth<X> assign{&value, index++};
    Src::visit_fields(*src, assign);
  }
  template <class Sub>
  void section(const char*, const char*, Sub& sub, const char* const* = nullptr) {
    Sub::visit_fields(sub, *this);
  }
};

struct CountLeaves {
  int count = 0;
  template <class X>
  void operator()(const FieldInfo&, const X&) {
    ++count;
  }
  template <class Sub>
  void section(const char*, const char*, const Sub& sub, const char* const* = nullptr) {
    std::remove_const_t<Sub>::visit_fields(sub, *this);
  }
};

}  // namespace fields_detail

/// Visit the fields of `object` (a struct with a field list).
template <class P, class V>
void visit_fields(P& object, V& visitor) {
  std::remove_const_t<P>::visit_fields(object, visitor);
}

/// How many leaves the field list of `object` has, derived ones and nested sections'
/// included.
template <class P>
int field_count(const P& object) {
  fields_detail::CountLeaves counter;
  std::remove_const_t<P>::visit_fields(object, counter);
  return counter.count;
}

/// Copy every field of `src` into a `Dst` of the same shape (the same template on
/// another scalar): floating-point fields convert, the others copy. Used once per set
/// of parameters (its cost is quadratic in the number of fields), never per step.
template <class Dst, class Src>
Dst field_cast(const Src& src) {
  Dst dst{};
  fields_detail::CopyFrom<Src> copy{&src};
  Dst::visit_fields(dst, copy);
  return dst;
}

/// `cast<float>(params)`: a `P<double>` parameter struct as `P<float>` (and back).
template <class U, template <class> class P, class T>
P<U> cast(const P<T>& src) {
  return field_cast<P<U>>(src);
}

}  // namespace ehctl

/// One leaf of a field list whose key is the member's name.
#define EHCTL_FIELD(visitor, self, member, what, unit, source) \
  (visitor)(::ehctl::FieldInfo{#member, what, unit, source}, (self).member)
/// One leaf whose key differs from the member's name (e.g. a dotted key).
#define EHCTL_FIELD_AS(visitor, self, member, key, what, unit, source) \
  (visitor)(::ehctl::FieldInfo{key, what, unit, source}, (self).member)
/// A leaf set by the owner, not read from a parameter file.
#define EHCTL_DERIVED_FIELD(visitor, self, member, what, unit)                        \
  (visitor)(::ehctl::FieldInfo{#member, what, unit, "", ::ehctl::FieldRole::kDerived}, \
            (self).member)
