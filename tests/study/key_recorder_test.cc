// The key recorder hears every key a reader asks for, with the unit, range and default the reader
// states; `design keys KIND` lists what it heard from a kind's reader over the shipped studies.

#include "design/study/key_recorder.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "design/study/input.h"
#include "design/study/runner.h"
#include "design/study/study_kind.h"

namespace design::study {
namespace {

// The entry for `key` of `table`, or a failure naming what was heard.
KeyEntry Find(const std::vector<KeyEntry>& keys, const std::string& table, const std::string& key) {
  std::string heard;
  for (const auto& k : keys) {
    if (k.table == table && k.key == key) return k;
    heard += " " + k.table + "." + k.key;
  }
  ADD_FAILURE() << "no key " << table << "." << key << " among:" << heard;
  return {};
}

// A small reader of the shape the study kinds have: required and defaulted values, a choice,
// an optional key checked with Has(), an optional table and an array of tables.
void ReadToy(const Table& root) {
  const Table rotor = root.Subtable("rotor");
  rotor.Quantity("speed_rpm", unit::kRpm, Range::Closed(0, 60000));
  rotor.Quantity("gap_um", unit::kMicrometre, Range::Positive(), 500);
  rotor.Integer("modes", 2, 60, 8);
  rotor.Choice("method", {"automatic", "rk4"}, "automatic");
  if (rotor.Has("load_torque_Nm")) {
    rotor.Quantity("load_torque_Nm", unit::kNewtonMetre, Range::NonNegative());
  }
  root.OptionalSubtable("imbalance");
  for (const Table& amb : root.TableArray("ambs", 1)) {
    amb.String("name");
    amb.Quantity("x_m", unit::kMetre, Range::Closed(0, 10));
  }
}

TEST(KeyRecorder, HearsKeyUnitRangeAndDefaultFromTheReader) {
  auto in = StudyInput::Parse(
      "[rotor]\nspeed_rpm = 4815\n[[ambs]]\nname = \"AMB1\"\nx_m = 1.2\n"
      "[[ambs]]\nname = \"AMB2\"\nx_m = 3.6\n",
      "toy.toml");
  KeyRecorder recorder;
  in.AttachRecorder(&recorder);
  recorder.StartFile();
  ReadToy(in.Root());
  in.CheckAllKnown();
  const std::vector<KeyEntry> keys = recorder.Keys();

  const KeyEntry speed = Find(keys, "rotor", "speed_rpm");
  EXPECT_EQ(speed.type, "number");
  EXPECT_EQ(speed.unit, "revolutions per minute");
  EXPECT_EQ(speed.allowed, "[0, 60000]");
  EXPECT_EQ(speed.default_value, "required");
  EXPECT_EQ(speed.files_with_key, 1);
  // The default overload reads through the required one: heard once, with its default.
  const KeyEntry gap = Find(keys, "rotor", "gap_um");
  EXPECT_EQ(gap.unit, "micrometres");
  EXPECT_EQ(gap.allowed, "> 0");
  EXPECT_EQ(gap.default_value, "500");
  EXPECT_EQ(gap.files_with_key, 0);
  const KeyEntry modes = Find(keys, "rotor", "modes");
  EXPECT_EQ(modes.type, "integer");
  EXPECT_EQ(modes.allowed, "[2, 60]");
  EXPECT_EQ(modes.default_value, "8");
  const KeyEntry method = Find(keys, "rotor", "method");
  EXPECT_EQ(method.type, "choice");
  EXPECT_EQ(method.allowed, "\"automatic\", \"rk4\"");
  EXPECT_EQ(method.default_value, "\"automatic\"");
  // Checked for and absent: known as optional, but not what it would be read as.
  const KeyEntry torque = Find(keys, "rotor", "load_torque_Nm");
  EXPECT_EQ(torque.type, "?");
  EXPECT_EQ(torque.default_value, "optional");
  EXPECT_EQ(Find(keys, "", "imbalance").default_value, "optional");
  EXPECT_EQ(Find(keys, "", "imbalance").type, "table");
  EXPECT_EQ(Find(keys, "", "rotor").default_value, "required");
  const KeyEntry ambs = Find(keys, "", "ambs");
  EXPECT_EQ(ambs.type, "array of tables");
  EXPECT_EQ(ambs.default_value, "required");
  // The entries of an array of tables are one table, "ambs[]".
  const KeyEntry x = Find(keys, "ambs[]", "x_m");
  EXPECT_EQ(x.unit, "metres");
  EXPECT_EQ(x.files_with_key, 1);
  // Tables in path order, the top level first; keys of a table in the order read.
  ASSERT_FALSE(keys.empty());
  EXPECT_EQ(keys.front().table, "");
  for (std::size_t i = 1; i < keys.size(); ++i) EXPECT_LE(keys[i - 1].table, keys[i].table);
  EXPECT_EQ(Find(keys, "rotor", "speed_rpm").key, "speed_rpm");
}

TEST(KeyRecorder, MergesFilesAndNamesWhatDependsOnTheFile) {
  KeyRecorder recorder;
  for (const char* text : {"[rotor]\nspeed_rpm = 1\nload_torque_Nm = 5\n[[ambs]]\nname = \"A\"\n"
                           "x_m = 1\n",
                           "[rotor]\nspeed_rpm = 2\n[[ambs]]\nname = \"B\"\nx_m = 2\n"}) {
    auto in = StudyInput::Parse(text, "toy.toml");
    in.AttachRecorder(&recorder);
    recorder.StartFile();
    ReadToy(in.Root());
  }
  // A reader whose range depends on the file (a position bounded by a length it read).
  for (const double length : {4.0, 6.0}) {
    auto in = StudyInput::Parse("x_m = 1\n", "len.toml");
    in.AttachRecorder(&recorder);
    recorder.StartFile();
    in.Root().Quantity("x_m", unit::kMetre, Range::Closed(0, length));
  }
  const std::vector<KeyEntry> keys = recorder.Keys();
  EXPECT_EQ(recorder.files(), 4);
  // Read in one file, checked for in both: optional, with the type and unit it was read as.
  const KeyEntry torque = Find(keys, "rotor", "load_torque_Nm");
  EXPECT_EQ(torque.type, "number");
  EXPECT_EQ(torque.unit, "newton metres");
  EXPECT_EQ(torque.default_value, "optional");
  EXPECT_EQ(torque.files_with_key, 1);
  EXPECT_EQ(Find(keys, "rotor", "speed_rpm").files_with_key, 2);
  EXPECT_FALSE(Find(keys, "rotor", "speed_rpm").depends_on_file);
  const KeyEntry x = Find(keys, "", "x_m");
  EXPECT_TRUE(x.depends_on_file);
  EXPECT_EQ(x.allowed, "[0, 4]");  // the first file's
}

TEST(KeyRecorder, ReadingWithoutARecorderIsUnchanged) {
  // No recorder attached: the readers validate exactly as before (and nothing is heard).
  const auto in =
      StudyInput::Parse("[rotor]\nspeed_rpm = 4815\n[[ambs]]\nname = \"A\"\nx_m = 1\n", "toy.toml");
  ReadToy(in.Root());
  EXPECT_NO_THROW(in.CheckAllKnown());
  EXPECT_NEAR(in.AsSI().at("rotor.gap_m").get<double>(), 500e-6, 1e-18);
}

TEST(DesignKeys, TheLaminateKindListsItsKeysWithTheirUnits) {
  const KindKeys k =
      ReadKindKeys(BuiltinStudies(), "laminate", std::string(DESIGN_SOURCE_DIR) + "/studies");
  ASSERT_EQ(k.files.size(), 1u);
  EXPECT_EQ(k.files[0], "laminate/fmc_table_5_1.toml");
  EXPECT_TRUE(k.failed.empty());
  const KeyEntry kind = Find(k.keys, "", "kind");
  EXPECT_EQ(kind.type, "choice");
  EXPECT_NE(kind.allowed.find("\"amb_frequency_response\""), std::string::npos) << kind.allowed;
  const KeyEntry density = Find(k.keys, "ply", "density_kg_m3");
  EXPECT_EQ(density.unit, "kilograms per cubic metre");
  EXPECT_EQ(density.allowed, "> 0");
  EXPECT_EQ(density.default_value, "required");
  const KeyEntry modulus = Find(k.keys, "ply", "longitudinal_modulus_GPa");
  EXPECT_EQ(modulus.unit, "gigapascals");
  const KeyEntry loss = Find(k.keys, "ply", "shear_loss_factor");
  EXPECT_EQ(loss.unit, "");
  EXPECT_EQ(loss.allowed, "[0, 2]");
  EXPECT_EQ(loss.default_value, "0");
  const KeyEntry tn = Find(k.keys, "temperature", "nominal_temperature_degF");
  EXPECT_EQ(tn.type, "temperature");
  EXPECT_EQ(tn.unit, "degrees Fahrenheit (absolute)");
  EXPECT_EQ(Find(k.keys, "layup", "angles_deg").unit, "degrees");
  EXPECT_EQ(Find(k.keys, "tube", "outer_diameter_m").unit, "metres");
  // The report: one heading per table, the caveat, a row per key.
  const std::string report = k.Report();
  for (const char* expected :
       {"Keys of a study of kind \"laminate\"", "laminate/fmc_table_5_1.toml", "is missing here",
        "[ply]", "density_kg_m3", "kilograms per cubic metre", "(top level)"}) {
    EXPECT_NE(report.find(expected), std::string::npos) << expected << "\n" << report;
  }
}

TEST(DesignKeys, EveryKindHasAShippedStudyToReadItsKeysFrom) {
  // `design keys KIND` needs a shipped study of every kind, and each must validate under the
  // recorder (which must not change what a reader accepts).
  const StudyRegistry registry = BuiltinStudies();
  for (const auto& kind : registry.names()) {
    SCOPED_TRACE(kind);
    const KindKeys k = ReadKindKeys(registry, kind, std::string(DESIGN_SOURCE_DIR) + "/studies");
    EXPECT_FALSE(k.files.empty());
    EXPECT_TRUE(k.failed.empty()) << (k.failed.empty() ? "" : k.failed.front());
    EXPECT_GT(k.keys.size(), 5u);
    EXPECT_EQ(Find(k.keys, "", "kind").files_with_key, static_cast<int>(k.files.size()));
  }
  // Known keys of the FE kinds, with the units their readers state.
  const KindKeys rd =
      ReadKindKeys(registry, "rotordynamics", std::string(DESIGN_SOURCE_DIR) + "/studies");
  EXPECT_EQ(Find(rd.keys, "driveline.ambs[]", "bias_current_A").unit, "amperes");
  EXPECT_EQ(Find(rd.keys, "driveline.segments[]", "outer_diameter_m").unit, "metres");
  EXPECT_EQ(Find(rd.keys, "modes", "speed_rpm").unit, "revolutions per minute");
  EXPECT_EQ(Find(rd.keys, "driveline", "element").allowed,
            "\"euler_bernoulli\", \"rayleigh\", \"timoshenko\"");
  EXPECT_EQ(Find(rd.keys, "driveline", "element").default_value, "\"timoshenko\"");
}

TEST(DesignKeys, AnUnknownKindIsRefusedWithTheKinds) {
  const StudyRegistry registry = BuiltinStudies();
  try {
    ReadKindKeys(registry, "lamnate", std::string(DESIGN_SOURCE_DIR) + "/studies");
    FAIL() << "an unknown kind was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown study kind \"lamnate\""), std::string::npos) << what;
    for (const auto& name : registry.names()) {
      EXPECT_NE(what.find(name), std::string::npos) << name << ": " << what;
    }
  }
}

TEST(Readme, TheKindsTableListsEveryRegisteredKind) {
  // A new user reads the README's table of kinds first: a kind missing there is hidden.
  std::ifstream is(std::string(DESIGN_SOURCE_DIR) + "/README.md");
  std::stringstream text;
  text << is.rdbuf();
  const std::string readme = text.str();
  ASSERT_FALSE(readme.empty());
  for (const auto& name : BuiltinStudies().names()) {
    EXPECT_NE(readme.find("\n| `" + name + "` |"), std::string::npos)
        << "README.md's kinds table has no row for " << name;
  }
}

}  // namespace
}  // namespace design::study
