// Field lists (include/ehctl/core/fields.hpp) as the single place a parameter is named:
// a field added to a Params struct's list shows up in the YAML schema (`ehctl params`
// text and --params round trip) and in cast<float>() with no other edit.
#include <gtest/gtest.h>

#include <string>
#include <type_traits>
#include <vector>

#include "ehctl/control/dcm_controller.hpp"
#include "ehctl/control/ehb_pressure_controller.hpp"
#include "ehctl/control/ehs_force_controller.hpp"
#include "ehctl/core/fields.hpp"
#include "ehctl/friction/lugre.hpp"
#include "ehctl/friction/tustin.hpp"
#include "ehctl/plant/dcm_params.hpp"
#include "ehctl/plant/dcm_sensors.hpp"
#include "ehctl/plant/ehb_params.hpp"
#include "ehctl/plant/ehb_sensors.hpp"
#include "ehctl/plant/ehs_params.hpp"
#include "ehctl/plant/ehs_sensors.hpp"
#include "errors.hpp"
#include "param_schema.hpp"

namespace ehctl::cli {
namespace {

// ---- two versions of a test-only parameter struct: V2 = V1 plus one field -----------

template <typename T>
struct ToyBranch {
  T level = T(1.5);
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, level, "a level", "N", "test");
  }
};

template <typename T>
struct ToyV1 {
  T gain = T(2.5);
  int count = 3;
  bool enabled = true;
  friction::StribeckShape shape = friction::StribeckShape::kExponential;
  ToyBranch<T> branch{};
  T derived = T(9);
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    EHCTL_FIELD(v, self, gain, "a gain", "1/s", "test");
    EHCTL_FIELD(v, self, count, "a count", "-", "test");
    EHCTL_FIELD(v, self, enabled, "a switch", "-", "test");
    EHCTL_FIELD(v, self, shape, "a choice", "-", "test");
    v.section("branch", "a nested struct", self.branch);
    EHCTL_DERIVED_FIELD(v, self, derived, "set by the owner", "-");
  }
};

template <typename T>
struct ToyV2 : ToyV1<T> {
  T added = T(0.125);  // the new field: one member, one line in the list
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    ToyV1<T>::visit_fields(self, v);
    EHCTL_FIELD(v, self, added, "the added field", "m", "test");
  }
};

// ---- generic helpers: they know no field by name ------------------------------------

// Every leaf as a double, in list order (enums by value), with its role.
struct Leaf {
  std::string name;
  double value;
  bool parameter;
};
struct Collect {
  std::vector<Leaf> leaves;
  std::string prefix;
  template <class X>
  void operator()(const FieldInfo& info, const X& value) {
    double v = 0;
    if constexpr (std::is_enum_v<X>) v = static_cast<double>(static_cast<int>(value));
    else v = static_cast<double>(value);
    leaves.push_back({prefix + info.name, v, info.role == FieldRole::kParameter});
  }
  template <class Sub>
  void section(const char* name, const char*, const Sub& sub, const char* const* hidden = nullptr) {
    Collect child{{}, *name ? prefix + name + "." : prefix};
    std::remove_const_t<Sub>::visit_fields(sub, child);
    for (auto& leaf : child.leaves) {
      const std::string local = leaf.name.substr(child.prefix.size());
      if (is_hidden(hidden, local.c_str())) leaf.parameter = false;
      leaves.push_back(leaf);
    }
  }
};
template <class P>
std::vector<Leaf> leaves_of(const P& p) {
  Collect c;
  visit_fields(p, c);
  return c.leaves;
}

// Sets every leaf to a value no default has (and that float holds exactly).
struct Perturb {
  int index = 0;
  template <class X>
  void operator()(const FieldInfo&, X& value) {
    ++index;
    if constexpr (std::is_same_v<X, bool>) value = !value;
    else if constexpr (std::is_enum_v<X>) value = static_cast<X>(static_cast<int>(value) == 0 ? 1 : 0);
    else if constexpr (std::is_integral_v<X>) value = X(100 + index);
    else value = X(0.5 + 0.25 * index + 1.0 / 1024);
  }
  template <class Sub>
  void section(const char*, const char*, Sub& sub, const char* const* = nullptr) {
    Sub::visit_fields(sub, *this);
  }
};

template <template <class> class P>
void expect_single_place(const std::string& prefix) {
  P<double> changed;
  Perturb perturb;
  visit_fields(changed, perturb);

  // `ehctl params` text: ParamSchema::to_yaml is what the command prints.
  ParamSchema schema;
  register_fields(schema, prefix, changed);
  const std::string text = schema.to_yaml(prefix, {});

  // --params round trip into the defaults.
  P<double> loaded;
  ParamSchema reader;
  register_fields(reader, prefix, loaded);
  reader.load_yaml_text(text, "round-trip.yaml");

  // cast<float>() and back.
  const P<float> as_float = field_cast<P<float>>(changed);
  const P<double> back = field_cast<P<double>>(as_float);

  const auto expected = leaves_of(changed);
  const auto defaults = leaves_of(P<double>{});
  const auto got_yaml = leaves_of(loaded);
  const auto got_float = leaves_of(as_float);
  const auto got_back = leaves_of(back);
  ASSERT_EQ(got_yaml.size(), expected.size());
  ASSERT_EQ(got_float.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const Leaf& leaf = expected[i];
    ASSERT_NE(leaf.value, defaults[i].value) << leaf.name;  // the perturbation took
    EXPECT_EQ(got_float[i].value, static_cast<double>(static_cast<float>(leaf.value))) << leaf.name;
    EXPECT_EQ(got_back[i].value, leaf.value) << leaf.name;
    const std::string key = prefix + "." + leaf.name;
    if (leaf.parameter) {
      EXPECT_NE(schema.find(key), nullptr) << key;
      EXPECT_EQ(got_yaml[i].value, leaf.value) << key;
    } else {
      EXPECT_EQ(schema.find(key), nullptr) << key << " is set by its owner, not a file key";
      EXPECT_EQ(got_yaml[i].value, defaults[i].value) << key;
    }
  }
}

TEST(FieldList, TestStructRoundTripsThroughYamlAndFloat) { expect_single_place<ToyV1>("toy"); }

TEST(FieldList, AFieldAddedToTheListIsEverywhereWithoutAnotherEdit) {
  expect_single_place<ToyV2>("toy");
  ToyV2<double> p;
  p.added = 0.375;
  ParamSchema schema;
  register_fields(schema, "toy", p);
  const std::string text = schema.to_yaml("toy", {});
  EXPECT_NE(text.find("  added: 0.375"), std::string::npos) << text;
  EXPECT_NE(text.find("# the added field [m], test"), std::string::npos) << text;
  EXPECT_EQ(cast<float>(p).added, 0.375f);
  schema.apply_set("toy.added=2");
  EXPECT_EQ(p.added, 2.0);
}

// The library's parameter sets: every field reaches the float path and every
// parameter the schema (the pedal-ratio copy the hand-written casts once missed).
template <typename T>
using Chain = typename control::EhbPressureController<T>::Params;
template <typename T>
using EhsController = typename control::EhsForceController<T>::Params;

TEST(FieldList, EhbPlantSensorsAndChain) {
  expect_single_place<plant::EhbParams>("plant");
  expect_single_place<plant::EhbSensorParams>("sensors");
  expect_single_place<Chain>("controller");
}

TEST(FieldList, EhsPlantSensorsAndController) {
  expect_single_place<plant::EhsParams>("plant");
  expect_single_place<plant::EhsSensorParams>("sensors");
  expect_single_place<EhsController>("controller");
}

template <typename T>
using DcmController = typename control::DcmPositionController<T>::Params;

TEST(FieldList, DcmPlantSensorsAndController) {
  expect_single_place<plant::DcmParams>("plant");
  expect_single_place<plant::DcmSensorParams>("sensors");
  expect_single_place<DcmController>("controller");
}

TEST(FieldList, FrictionModels) {
  expect_single_place<friction::TustinParams>("friction.tustin");
  expect_single_place<friction::LugreParams>("friction.lugre");
}

// ---- the schema's typing and validation ------------------------------------------

TEST(ParamSchemaTypes, IntegersAreParsedAsIntegersInRange) {
  plant::EhbParams<double> p;
  ParamSchema schema;
  register_fields(schema, "plant", p);
  for (const char* bad : {"plant.substeps=1e12", "plant.substeps=12.5", "plant.substeps=0x10",
                          "plant.substeps=99999999999999999999"}) {
    EXPECT_THROW(schema.apply_set(bad), InputError) << bad;
  }
  EXPECT_EQ(p.substeps, 50);
  schema.apply_set("plant.substeps=-3");
  EXPECT_EQ(p.substeps, -3);
  EXPECT_THROW(schema.validate(), InputError);  // validate() bounds it physically
}

TEST(ParamSchemaTypes, ValidationNamesTheNestedKeyAndItsOrigin) {
  Chain<double> p = Chain<double>::from_plant({}, {});
  ParamSchema schema;
  register_fields(schema, "controller", p);
  schema.apply_set("controller.pedal.lambda=0");
  try {
    schema.validate();
    FAIL() << "pedal.lambda = 0 passed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--set controller.pedal.lambda=0: controller.pedal.lambda"),
              std::string::npos)
        << e.what();
  }
}

TEST(ParamSchemaTypes, DuplicateKeysAndSectionsAreErrors) {
  plant::EhbParams<double> p;
  ParamSchema schema;
  register_fields(schema, "plant", p);
  EXPECT_THROW(schema.load_yaml_text("plant:\n  inertia: 1\n  inertia: 2\n", "dup.yaml"),
               InputError);
  EXPECT_THROW(schema.load_yaml_text("plant:\n  inertia: 1\nplant:\n  substeps: 3\n", "dup.yaml"),
               InputError);
  schema.load_yaml_text("plant:\n  inertia: 1\n  substeps: 3\n", "ok.yaml");
  EXPECT_EQ(p.inertia, 1.0);
  EXPECT_EQ(p.substeps, 3);
}

}  // namespace
}  // namespace ehctl::cli
