// The automobile config: the shipped default.yaml equals the compiled-in defaults (the
// paper's numbers), partial files keep the defaults, and every malformed input is refused
// with a message that names the field.
#include "frode/models/automobile/config.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace frode::automobile {
namespace {

std::string DefaultYamlPath() { return std::string(FRODE_SOURCE_DIR) + "/models/automobile/default.yaml"; }

TEST(AutomobileConfig, DefaultYamlEqualsTheCompiledInDefaults) {
  std::string error;
  const auto loaded = LoadAutomobileConfig(DefaultYamlPath(), &error);
  ASSERT_TRUE(loaded.has_value()) << error;
  EXPECT_TRUE(*loaded == AutomobileConfig{});
  // Field by field for the paper's numbers, so a mismatch says where.
  const AutomobileConfig& c = *loaded;
  EXPECT_EQ(c.plant.x0, -1.5);
  EXPECT_EQ(c.plant.disturbance_amplitude, 0.5);
  EXPECT_EQ(c.bounds.a_min, 0.5);
  EXPECT_EQ(c.bounds.a_max, 1.5);
  EXPECT_EQ(c.bounds.b_min, 1.0);
  EXPECT_EQ(c.bounds.b_max, 2.0);
  EXPECT_EQ(c.bounds.d_bar, 0.5);
  EXPECT_EQ(c.bounds.b1, 3.0);
  EXPECT_EQ(c.bounds.b2, 0.5);
  EXPECT_EQ(c.bounds.c1, 0.1);
  EXPECT_EQ(c.bounds.c2, 1.5);
  EXPECT_EQ(c.measurement.amplitude, 0.045);
  EXPECT_FALSE(c.measurement.order.has_value());
  EXPECT_EQ(c.measurement_order(), 0.3);
  EXPECT_EQ(c.controller.epsilon0, 0.3);
  EXPECT_EQ(c.controller.delta, 10.0);
  EXPECT_EQ(c.controller.beta_bar, 12.0);
  EXPECT_EQ(c.controller.alpha, 0.3);
  EXPECT_EQ(c.simulation.h, 1e-3);
  EXPECT_EQ(c.simulation.T, 50.0);
  EXPECT_EQ(c.simulation.formulation, Formulation::kSampled);
  EXPECT_EQ(c.robustness.references.size(), 4u);
}

TEST(AutomobileConfig, EveryDefaultReferenceStartsAtTheOnePaperValueAndMeetsAssumption1) {
  const AutomobileConfig c;
  EXPECT_DOUBLE_EQ(c.reference.Value(0.0), 0.5);
  for (const ReferenceConfig& r : c.robustness.references) {
    EXPECT_DOUBLE_EQ(r.Value(0.0), 0.5) << r.Describe();
    EXPECT_LE(r.ValueBound(), c.bounds.b1) << r.Describe();
    EXPECT_LE(r.DerivativeBound(), c.bounds.b2) << r.Describe();
    // The derivative is the derivative (central difference).
    for (double t : {0.3, 2.0, 17.0}) {
      const double fd = (r.Value(t + 1e-6) - r.Value(t - 1e-6)) / 2e-6;
      EXPECT_NEAR(r.Derivative(t), fd, 1e-7) << r.Describe() << " t " << t;
      EXPECT_LE(std::abs(r.Value(t)), r.ValueBound() + 1e-15);
      EXPECT_LE(std::abs(r.Derivative(t)), r.DerivativeBound() + 1e-15);
    }
  }
  EXPECT_EQ(c.reference.Describe(), "0.5 cos(1 t)");
}

TEST(AutomobileConfig, PartialFilesKeepTheDefaults) {
  std::string error;
  const auto c = ParseAutomobileConfig(
      "controller: {beta_bar: 20}\n"
      "reference: {type: sine, amplitude: 0.2}\n"
      "measurement: {order: 0.5, amplitude: -0.045}\n"
      "actuator: {saturation: clip, level: 50}\n"
      "simulation: {history: direct, T: 5}\n",
      "partial.yaml", &error);
  ASSERT_TRUE(c.has_value()) << error;
  EXPECT_EQ(c->controller.beta_bar, 20.0);
  EXPECT_EQ(c->controller.delta, 10.0);
  EXPECT_EQ(c->reference.type, ReferenceType::kSine);
  EXPECT_EQ(c->reference.amplitude, 0.2);
  EXPECT_EQ(c->reference.offset, 0.5);  // the sine type's default
  EXPECT_EQ(c->measurement_order(), 0.5);
  EXPECT_EQ(c->measurement.amplitude, -0.045);
  EXPECT_EQ(c->actuator.saturation, Saturation::kClip);
  EXPECT_EQ(c->actuator.Apply(80.0), 50.0);
  EXPECT_EQ(c->history(), HistoryType::kDirect);
  EXPECT_EQ(c->simulation.T, 5.0);
  EXPECT_EQ(c->simulation.h, 1e-3);

  const auto empty = ParseAutomobileConfig("", "empty.yaml", &error);
  ASSERT_TRUE(empty.has_value()) << error;
  EXPECT_TRUE(*empty == AutomobileConfig{});
}

TEST(AutomobileConfig, MultisineAndConstantReferences) {
  std::string error;
  const auto c = ParseAutomobileConfig(
      "reference:\n"
      "  type: multisine\n"
      "  offset: 0.1\n"
      "  components:\n"
      "    - {amplitude: 0.25, frequency: 2, phase: 0}\n"
      "    - {amplitude: 0.15, frequency: 0.5}\n"
      "robustness:\n"
      "  references: [{type: constant, value: 0.5}]\n",
      "m.yaml", &error);
  ASSERT_TRUE(c.has_value()) << error;
  ASSERT_EQ(c->reference.components.size(), 2u);
  EXPECT_DOUBLE_EQ(c->reference.Value(0.0), 0.5);
  EXPECT_DOUBLE_EQ(c->reference.DerivativeBound(), 0.25 * 2 + 0.15 * 0.5);
  ASSERT_EQ(c->robustness.references.size(), 1u);
  EXPECT_EQ(c->robustness.references[0].type, ReferenceType::kConstant);
  EXPECT_DOUBLE_EQ(c->robustness.references[0].Value(3.0), 0.5);
}

TEST(AutomobileConfig, SaturationsHaveUnitSlopeAndTheirLevel) {
  for (Saturation s : {Saturation::kTanh, Saturation::kArctan, Saturation::kClip}) {
    ActuatorConfig a;
    a.saturation = s;
    a.level = 4.0;
    EXPECT_NEAR(a.Apply(1e-6) / 1e-6, 1.0, 1e-6) << ToString(s);
    EXPECT_LE(std::abs(a.Apply(1e6)), 4.0 + 1e-12) << ToString(s);
    EXPECT_GT(std::abs(a.Apply(1e6)), 3.99) << ToString(s);
    EXPECT_EQ(a.Apply(-7.0), -a.Apply(7.0)) << ToString(s);
  }
  EXPECT_EQ(ActuatorConfig{}.Apply(240.0), 240.0);
}

struct BadConfig {
  const char* yaml;
  const char* message;  // the fragment the error must contain
};

class AutomobileConfigErrors : public ::testing::TestWithParam<BadConfig> {};

TEST_P(AutomobileConfigErrors, NameTheFieldPath) {
  std::string error;
  const auto c = ParseAutomobileConfig(GetParam().yaml, "config.yaml", &error);
  EXPECT_FALSE(c.has_value());
  EXPECT_NE(error.find(GetParam().message), std::string::npos) << error;
  EXPECT_EQ(error.rfind("config.yaml: ", 0), 0u) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, AutomobileConfigErrors,
    ::testing::Values(
        BadConfig{"controller: {alpha: 1.3}", "config.yaml: controller.alpha: must lie in (0, 1), got 1.3"},
        BadConfig{"controller: {alpha: abc}", "controller.alpha: expected a number, got 'abc'"},
        BadConfig{"controller: {gain: 3}", "controller.gain: unknown key (known: epsilon0, delta, beta_bar, alpha)"},
        BadConfig{"gain: 3", "config.yaml: gain: unknown key"},
        BadConfig{"plant: {b_p: -1}", "plant.b_p: must be > 0, got -1"},
        BadConfig{"plant: 3", "plant: expected a mapping"},
        BadConfig{"plant: {a_p: [1, 2]}", "plant.a_p: expected a number, got a list"},
        BadConfig{"bounds: {a_min: 2}", "bounds.a_max: must be >= bounds.a_min = 2, got 1.5"},
        BadConfig{"reference: {type: square}", "reference.type: unknown reference type 'square'"},
        BadConfig{"reference: {type: constant, amplitude: 1}", "reference.amplitude: unknown key (known: type, value)"},
        BadConfig{"reference: {type: multisine, components: [{amplitude: 1, freq: 2}]}",
                  "reference.components[0].freq: unknown key"},
        BadConfig{"reference: {type: multisine, components: []}", "reference.components: needs 1 to"},
        BadConfig{"measurement: {order: 3}", "measurement.order: must lie in (0, 2]"},
        BadConfig{"measurement: {rule: simpson}", "measurement.rule: unknown rule 'simpson'"},
        BadConfig{"actuator: {saturation: soft}", "actuator.saturation: unknown saturation 'soft'"},
        BadConfig{"actuator: {level: 0}", "actuator.level: must be > 0, got 0"},
        BadConfig{"simulation: {h: 0}", "simulation.h: must be > 0, got 0"},
        BadConfig{"simulation: {h: 1e-9}", "simulation.h: T / h = "},
        BadConfig{"simulation: {T: .inf}", "simulation.T: must be finite"},
        BadConfig{"simulation: {formulation: hybrid}", "simulation.formulation: unknown formulation 'hybrid'"},
        BadConfig{"simulation: {history: fast}", "simulation.history: unknown history strategy 'fast'"},
        BadConfig{"simulation: {rtol: 0}", "simulation.rtol: must lie in [1e-14, 1), got 0"},
        BadConfig{"simulation: {formulation: continuous, adaptive: true, rtol: -1e-6}",
                  "simulation.rtol: must lie in [1e-14, 1), got -1e-06"},
        BadConfig{"simulation: {atol: 0}", "simulation.atol: must be a finite number > 0, got 0"},
        BadConfig{"simulation: {adaptive: yes please}", "simulation.adaptive: expected true or false"},
        BadConfig{"simulation: {adaptive: true}",
                  "simulation.adaptive: the sampled formulation is a digital controller with the fixed sample time simulation.h"},
        BadConfig{"simulation: {formulation: continuous, adaptive: true, history: fft}",
                  "simulation.history: adaptive steps run with history soe, direct or auto, not 'fft': the fft needs a uniform mesh"},
        BadConfig{"robustness: {references: [{type: sine, frequency: -1}]}",
                  "robustness.references[0].frequency: must be >= 0, got -1"},
        BadConfig{"controller: {alpha: 0.3", "config.yaml: line "}));

TEST(AutomobileConfig, MissingFileIsAClearError) {
  std::string error;
  EXPECT_FALSE(LoadAutomobileConfig("/nonexistent/x.yaml", &error).has_value());
  EXPECT_EQ(error, "/nonexistent/x.yaml: cannot read the file: no such file");
}

TEST(AutomobileConfig, APathThatIsNotARegularFileIsAnError) {
  // A directory opens as a stream and reads as empty: it used to load the defaults.
  const auto dir = std::filesystem::temp_directory_path() / ("frode-config-dir-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string error;
  EXPECT_FALSE(LoadAutomobileConfig(dir.string(), &error).has_value());
  EXPECT_EQ(error, dir.string() + ": cannot read the file: is a directory, not a config file");
  std::filesystem::remove_all(dir);
  EXPECT_FALSE(LoadAutomobileConfig("/dev/null", &error).has_value());
  EXPECT_EQ(error, "/dev/null: cannot read the file: is not a regular file");
  EXPECT_FALSE(LoadAutomobileConfig("", &error).has_value());
  EXPECT_NE(error.find("an empty path"), std::string::npos) << error;
}

// What yaml-cpp lets through: the first of two equal keys used to win with the second
// never read, and a second document was ignored.
TEST(AutomobileConfig, DuplicateKeysAndExtraDocumentsAreErrorsNamingTheLine) {
  std::string error;
  EXPECT_FALSE(ParseAutomobileConfig("plant:\n  a_p: 1.0\n  a_p: 2.0\n", "c.yaml", &error));
  EXPECT_EQ(error, "c.yaml: line 3, column 3: duplicate key 'plant.a_p' (first at line 2); each key may appear once");
  EXPECT_FALSE(ParseAutomobileConfig("plant: {a_p: 1}\ncontroller: {}\nplant: {b_p: 2}\n", "c.yaml", &error));
  EXPECT_EQ(error, "c.yaml: line 3, column 1: duplicate key 'plant' (first at line 1); each key may appear once");
  EXPECT_FALSE(ParseAutomobileConfig(
      "robustness:\n  references:\n    - {type: sine, type: cosine}\n", "c.yaml", &error));
  EXPECT_NE(error.find("duplicate key 'robustness.references[0].type'"), std::string::npos) << error;
  EXPECT_FALSE(ParseAutomobileConfig("plant: {a_p: 1}\n---\nplant: {a_p: 3}\n", "c.yaml", &error));
  EXPECT_EQ(error, "c.yaml: line 3, column 1: a second YAML document (after '---'); a config is one document");
  // One document with its explicit markers is fine, and so is an empty file.
  EXPECT_TRUE(ParseAutomobileConfig("---\nplant: {a_p: 1.25}\n...\n", "c.yaml", &error)) << error;
  EXPECT_TRUE(ParseAutomobileConfig("", "c.yaml", &error)) << error;
}

// Found by fuzz/automobile_config_fuzzer: yaml-cpp's LoadAll never returns on this input
// (its parser reports a next document without advancing); it is an error naming the line.
TEST(AutomobileConfig, YamlThatStallsTheParserIsAnErrorNotAHang) {
  const std::string text = ",plant: {a_p: 1.2, b_p: 1.8}\nreference: {type:[ multisine, coonmntpes: [{amplitud :e0.3, freque1.y: 0.5}, {amplitude: 0.2, fre;quency: 1.5, phase: 0.1}]}\n";
  std::string error;
  EXPECT_FALSE(ParseAutomobileConfig(text, "c.yaml", &error));
  EXPECT_EQ(error, "c.yaml: line 1, column 1: the YAML parser makes no progress here (malformed input)");
}

TEST(AutomobileConfig, DeepNestingSaysSo) {
  const std::string deep = "plant: " + std::string(600, '[') + std::string(600, ']') + "\n";
  std::string error;
  EXPECT_FALSE(ParseAutomobileConfig(deep, "c.yaml", &error));
  EXPECT_NE(error.find("levels deep"), std::string::npos) << error;
  EXPECT_EQ(error.find("bad file"), std::string::npos) << error;
  // Below the parser's limit the depth is an ordinary type error of the field.
  const std::string nested = "plant: {a_p: " + std::string(100, '[') + std::string(100, ']') + "}\n";
  EXPECT_FALSE(ParseAutomobileConfig(nested, "c.yaml", &error));
  EXPECT_NE(error.find("plant.a_p: expected a number, got a list"), std::string::npos) << error;
}

TEST(AutomobileConfig, NamesRoundTrip) {
  for (Formulation f : {Formulation::kSampled, Formulation::kContinuous})
    EXPECT_EQ(FormulationFromString(ToString(f)), f);
  for (Saturation s : {Saturation::kNone, Saturation::kTanh, Saturation::kArctan, Saturation::kClip})
    EXPECT_EQ(SaturationFromString(ToString(s)), s);
  for (ReferenceType r : {ReferenceType::kCosine, ReferenceType::kSine, ReferenceType::kConstant,
                          ReferenceType::kMultiSine})
    EXPECT_EQ(ReferenceTypeFromString(ToString(r)), r);
}

}  // namespace
}  // namespace frode::automobile
