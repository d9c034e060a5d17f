// The study-file edge: every rejection names file, line, key, the bad value and what is
// allowed; units convert to SI by their named factors; includes merge with correct locations.

#include "design/study/input.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "design/study/sweep.h"
#include "study/expect_rejected.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;

using testing::ExpectRejected;

TEST(StudyInput, ConvertsUnitsToSI) {
  const auto in = StudyInput::Parse(
      "speed_rpm = 4815\nangle_deg = 8\ngap_um = 500\nwall_mm = 1.651\n"
      "temperature_deviation_degF = 100\nsens_percent_per_degF = -0.0625\n",
      "units.toml");
  const Table t = in.Root();
  constexpr double kTight = 1e-15;
  EXPECT_NEAR(t.Quantity("speed_rpm", unit::kRpm, Range::NonNegative()), 4815 * 2 * M_PI / 60,
              kTight * 1e3);
  EXPECT_NEAR(t.Quantity("angle_deg", unit::kDegree, Range::Any()), 8 * M_PI / 180, kTight);
  EXPECT_NEAR(t.Quantity("gap_um", unit::kMicrometre, Range::Positive()), 500e-6, kTight);
  EXPECT_NEAR(t.Quantity("wall_mm", unit::kMillimetre, Range::Positive()), 1.651e-3, kTight);
  // A deviation converts by 5/9 with no offset (100 °F of deviation is 55.6 K, not 310.9 K).
  EXPECT_NEAR(t.Quantity("temperature_deviation_degF", unit::kDegFDeviation, Range::Any()),
              100.0 * 5.0 / 9.0, kTight * 100);
  // −0.0625 %/°F is −0.1125 %/K.
  EXPECT_NEAR(t.Quantity("sens_percent_per_degF", unit::kPercentPerDegF, Range::Any()),
              -0.0625e-2 * 1.8, kTight);
  in.CheckAllKnown();
  const auto si = in.AsSI();
  EXPECT_NEAR(si.at("speed_rad_s").get<double>(), 504.2256, 1e-4);
  EXPECT_NEAR(si.at("temperature_deviation_K").get<double>(), 55.5556, 1e-4);
}

TEST(StudyInput, RejectsOutOfRangeWithLocationAndAllowedRange) {
  const auto in = StudyInput::Parse("[amb]\n\nbias_current_A = -2.5\n", "amb.toml");
  ExpectRejected(
      [&] {
        in.Root().Subtable("amb").Quantity("bias_current_A", unit::kAmpere, Range::Positive());
      },
      {"amb.toml:3:1", "amb.bias_current_A", "-2.5", "out of range", "> 0", "amperes"});
}

TEST(StudyInput, RejectsWrongType) {
  const auto in = StudyInput::Parse("speed_rpm = \"fast\"\n", "t.toml");
  ExpectRejected([&] { in.Root().Quantity("speed_rpm", unit::kRpm, Range::NonNegative()); },
                 {"t.toml:1:1", "speed_rpm", "expected a number", "a string", "\"fast\""});
}

TEST(StudyInput, RejectsMissingRequiredKey) {
  const auto in = StudyInput::Parse("[ply]\ndensity_kg_m3 = 1650\n", "ply.toml");
  ExpectRejected(
      [&] {
        in.Root().Subtable("ply").Quantity("longitudinal_modulus_GPa", unit::kGigapascal,
                                           Range::Positive());
      },
      {"ply.toml:1", "ply.longitudinal_modulus_GPa", "required key is missing", "gigapascals"});
}

TEST(StudyInput, RejectsUnknownKeyAndSuggestsTheNearest) {
  const auto in = StudyInput::Parse("[amb]\nbias_curent_A = 2.5\n", "typo.toml");
  const Table amb = in.Root().Subtable("amb");
  amb.Quantity("bias_current_A", unit::kAmpere, Range::Positive(), 2.5);
  ExpectRejected([&] { in.CheckAllKnown(); }, {"typo.toml:2:1", "amb.bias_curent_A", "unknown key",
                                               "did you mean \"bias_current_A\""});
}

TEST(StudyInput, RejectsUnusedTable) {
  const auto in = StudyInput::Parse("kind = \"x\"\n[stray]\na = 1\n", "stray.toml");
  in.Root().String("kind");
  ExpectRejected([&] { in.CheckAllKnown(); }, {"stray.toml:2", "stray", "unknown key"});
}

TEST(StudyInput, RejectsInvalidTomlWithLine) {
  ExpectRejected([] { StudyInput::Parse("a = 1\nb = = 2\n", "bad.toml"); },
                 {"bad.toml:2", "not valid TOML"});
}

TEST(StudyInput, RejectsBadChoiceListingTheAllowed) {
  const auto in = StudyInput::Parse("element = \"bernoulli\"\n", "c.toml");
  ExpectRejected(
      [&] {
        in.Root().Choice("element", {"euler_bernoulli", "rayleigh", "timoshenko"});
      },
      {"c.toml:1:1", "element", "\"bernoulli\" is not allowed",
       "\"euler_bernoulli\", \"rayleigh\", \"timoshenko\""});
}

TEST(StudyInput, RejectsArraysOfWrongLengthOrContent) {
  const auto in = StudyInput::Parse("positions_m = [1.33, \"x\"]\nangles_deg = []\n", "a.toml");
  ExpectRejected([&] { in.Root().Quantities("positions_m", unit::kMetre, Range::Any()); },
                 {"a.toml:1:1", "positions_m", "entry 1", "expected a number"});
  ExpectRejected([&] { in.Root().Quantities("angles_deg", unit::kDegree, Range::Any(), 1, 8); },
                 {"a.toml:2:1", "angles_deg", "has 0 entries", "1 to 8"});
}

TEST(StudyInput, RejectsIntegerOutOfRange) {
  const auto in = StudyInput::Parse("modes = 0\n", "i.toml");
  ExpectRejected([&] { in.Root().Integer("modes", 1, 200); },
                 {"i.toml:1:1", "modes", "out of range", "[1, 200]"});
}

// A required key that is missing because it is misspelt names the misspelling.
TEST(StudyInput, AMissingRequiredKeyNamesItsNearMiss) {
  const auto in = StudyInput::Parse("[amb]\nbias_curent_A = 2.5\n", "m.toml");
  ExpectRejected(
      [&] {
        in.Root().Subtable("amb").Quantity("bias_current_A", unit::kAmpere, Range::Positive());
      },
      {"m.toml:2:1", "amb.bias_current_A", "required key is missing", "bias_curent_A",
       "misspelling"});
  const auto far = StudyInput::Parse("[amb]\ngap_mm = 0.5\n", "f.toml");
  try {
    far.Root().Subtable("amb").Quantity("bias_current_A", unit::kAmpere, Range::Positive());
    ADD_FAILURE() << "a missing key must be refused";
  } catch (const StudyFileError& e) {
    EXPECT_EQ(std::string(e.what()).find("misspelling"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().line, 1) << e.what();  // the table's line
  }
}

// Every refusal names a line (issue 16: 26 named none): a key missing from the top level, which
// has no header line, names line 1; a misspelt top-level key names the misspelling's line.
TEST(StudyInput, AMissingTopLevelKeyNamesALine) {
  const auto in = StudyInput::Parse("# a study\n\ntitle = \"t\"\n", "top.toml");
  ExpectRejected([&] { in.Root().String("kind"); },
                 {"top.toml:1:1", "kind", "required key is missing"});
  const auto near = StudyInput::Parse("# a study\n\nkindd = \"floquet\"\n", "near.toml");
  ExpectRejected([&] { near.Root().String("kind"); },
                 {"near.toml:3:1", "kind", "required key is missing", "kindd"});
}

// A reader passing on a library message that echoes a huge value (the long fuzz found a 5 kB
// refusal: a design variable's 3000-character target echoed whole) is bounded at the edge.
TEST(StudyInput, AFailMessageIsBoundedWhateverItEchoes) {
  const auto in = StudyInput::Parse("[a]\nx = 1\n", "long.toml");
  const std::string huge(100000, 'z');
  try {
    in.Root().Subtable("a").Fail("x", "target \"" + huge + "\" is not a material");
    ADD_FAILURE() << "Fail must throw";
  } catch (const StudyFileError& e) {
    EXPECT_LT(std::string(e.what()).size(), 1600u);
    EXPECT_NE(std::string(e.what()).find("more bytes"), std::string::npos);
    EXPECT_EQ(e.where().line, 2);
  }
}

class IncludeFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("design_input_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "shared");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path dir_;
};

TEST_F(IncludeFiles, IncludedValuesAreOverriddenAndKeepTheirFileInErrors) {
  Write("shared/driveline.toml",
        "[shaft]\nlength_m = 3.335\nouter_diameter_m = 0.1143\n\nwall_mm = -1\n");
  const std::string study =
      Write("study.toml", "include = [\"shared/driveline.toml\"]\n[shaft]\nlength_m = 6.667\n");
  const auto in = StudyInput::Load(study);
  const Table shaft = in.Root().Subtable("shaft");
  EXPECT_DOUBLE_EQ(shaft.Quantity("length_m", unit::kMetre, Range::Positive()), 6.667);
  EXPECT_DOUBLE_EQ(shaft.Quantity("outer_diameter_m", unit::kMetre, Range::Positive()), 0.1143);
  // The bad value lives in the included file: the error must point there, not at the study.
  ExpectRejected([&] { shaft.Quantity("wall_mm", unit::kMillimetre, Range::Positive()); },
                 {"driveline.toml:5:1", "shaft.wall_mm", "-1", "> 0"});
  EXPECT_EQ(in.Files().size(), 2u);
}

// Arrays of named tables merge by name: moving one AMB of an included driveline takes one
// entry with its name and the changed key; the others stay; a new name is appended; remove =
// true deletes an entry. Unnamed arrays are still replaced whole.
TEST_F(IncludeFiles, NamedArrayEntriesMergeByNameAndUnnamedOnesAreReplaced) {
  Write("shared/driveline.toml",
        "[[ambs]]\nname = \"AMB1\"\nx_m = 1.0\nbias_current_A = 1.5\n"
        "[[ambs]]\nname = \"AMB2\"\nx_m = 2.0\nbias_current_A = 1.5\n"
        "[[ambs]]\nname = \"AMB3\"\nx_m = 3.0\n"
        "[[constraints]]\nx_m = 0.0\n[[constraints]]\nx_m = 6.0\n");
  const std::string study = Write("study.toml",
                                  "include = [\"shared/driveline.toml\"]\n"
                                  "[[ambs]]\nname = \"AMB2\"\nx_m = 2.5\n"
                                  "[[ambs]]\nname = \"AMB3\"\nremove = true\n"
                                  "[[ambs]]\nname = \"AMB4\"\nx_m = 4.0\n"
                                  "[[constraints]]\nx_m = 1.0\n");
  const auto in = StudyInput::Load(study);
  const std::vector<Table> ambs = in.Root().TableArray("ambs");
  ASSERT_EQ(ambs.size(), 3u);
  EXPECT_EQ(ambs[0].String("name"), "AMB1");
  EXPECT_EQ(ambs[1].String("name"), "AMB2");
  EXPECT_DOUBLE_EQ(ambs[1].Quantity("x_m", unit::kMetre, Range::Any()), 2.5);
  // The key the including file did not touch is the included file's.
  EXPECT_DOUBLE_EQ(ambs[1].Quantity("bias_current_A", unit::kAmpere, Range::Any()), 1.5);
  EXPECT_EQ(ambs[2].String("name"), "AMB4");
  const std::vector<Table> cons = in.Root().TableArray("constraints");
  ASSERT_EQ(cons.size(), 1u);
  EXPECT_DOUBLE_EQ(cons[0].Quantity("x_m", unit::kMetre, Range::Any()), 1.0);
  // The replacement is said, where the including file writes it; the named merge is not.
  const std::vector<std::string> notes = in.IncludeNotes();
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("study.toml:11"), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("[[constraints]] replaces the 2 included entries"), std::string::npos)
      << notes[0];
  EXPECT_TRUE(
      StudyInput::Load(Write("alone.toml", "[[constraints]]\nx_m = 1.0\n")).IncludeNotes().empty());
  // Removing a name the included file does not have is refused where it is written.
  const std::string bad = Write("bad.toml",
                                "include = [\"shared/driveline.toml\"]\n"
                                "[[ambs]]\nname = \"AMB9\"\nremove = true\n");
  ExpectRejected([&] { StudyInput::Load(bad); }, {"bad.toml:4", "ambs.remove", "AMB9"});
}

// An error in a value that the including file overrides points at the override, where the
// user wrote it, for a plain table and for a named array entry alike (the merge used to keep the
// included key, so the message named the included file's line of the value replaced).
TEST_F(IncludeFiles, AnErrorInAnOverridingValuePointsAtTheOverride) {
  Write("shared/driveline.toml",
        "[shaft]\nlength_m = 3.335\n\n[[ambs]]\nname = \"AMB1\"\nx_m = 1.0\n"
        "bias_current_A = 1.5\n");
  const std::string study = Write("study.toml",
                                  "include = [\"shared/driveline.toml\"]\n"
                                  "[shaft]\nlength_m = -6.667\n"
                                  "[[ambs]]\nname = \"AMB1\"\nbias_current_A = -2\n");
  const auto in = StudyInput::Load(study);
  ExpectRejected(
      [&] { in.Root().Subtable("shaft").Quantity("length_m", unit::kMetre, Range::Positive()); },
      {"study.toml:3", "shaft.length_m", "-6.667"});
  const std::vector<Table> ambs = in.Root().TableArray("ambs");
  ASSERT_EQ(ambs.size(), 1u);
  ExpectRejected([&] { ambs[0].Quantity("bias_current_A", unit::kAmpere, Range::Positive()); },
                 {"study.toml:6", "bias_current_A", "-2"});
  // A key the study did not touch still points at the included file.
  EXPECT_EQ(ambs[0].Location("x_m").file.find("driveline.toml") != std::string::npos, true)
      << ambs[0].Location("x_m").ToString();
}

// The shipped variant that moves one AMB writes only that entry's name and position.
TEST(ShippedIncludes, MovedAmbVariantKeepsTheOtherAmbsAndKeys) {
  const auto in = StudyInput::Load(std::string(DESIGN_SOURCE_DIR) +
                                   "/studies/drivelines/fmc_config2_amb2_at_3p66.toml");
  const std::vector<Table> ambs = in.Root().Subtable("driveline").TableArray("ambs");
  ASSERT_EQ(ambs.size(), 3u);
  EXPECT_DOUBLE_EQ(ambs[0].Quantity("x_m", unit::kMetre, Range::Any()), 1.3334);
  EXPECT_DOUBLE_EQ(ambs[1].Quantity("x_m", unit::kMetre, Range::Any()), 3.66);
  EXPECT_DOUBLE_EQ(ambs[2].Quantity("x_m", unit::kMetre, Range::Any()), 5.3336);
  EXPECT_DOUBLE_EQ(ambs[1].Quantity("bias_current_A", unit::kAmpere, Range::Any()), 1.5);
  EXPECT_EQ(ambs[1].String("segment"), "FMC shaft");
}

TEST_F(IncludeFiles, RejectsIncludeCycle) {
  Write("a.toml", "include = \"b.toml\"\nx = 1\n");
  Write("b.toml", "include = \"a.toml\"\ny = 2\n");
  ExpectRejected([&] { StudyInput::Load((dir_ / "a.toml").string()); },
                 {"b.toml:1", "include", "cycle"});
}

TEST_F(IncludeFiles, RejectsMissingInclude) {
  const std::string study = Write("s.toml", "x = 1\ninclude = \"nowhere.toml\"\n");
  ExpectRejected([&] { StudyInput::Load(study); },
                 {"s.toml:2", "include", "cannot read study file", "nowhere.toml"});
}

TEST_F(IncludeFiles, RejectsAnIncludeChainDeeperThanTheBoundNamingTheChain) {
  // 126 nested files used to overflow the stack (SIGSEGV); 40 used to load.
  for (int depth : {40, 126}) {
    for (int i = 0; i < depth; ++i) {
      Write("c" + std::to_string(i) + ".toml",
            "include = \"c" + std::to_string(i + 1) + ".toml\"\nx" + std::to_string(i) + " = 1\n");
    }
    Write("c" + std::to_string(depth) + ".toml", "y = 1\n");
    ExpectRejected([&] { StudyInput::Load((dir_ / "c0.toml").string()); },
                   {"c31.toml:1", "include", "nested more than 32 deep", "c0.toml -> ",
                    "c1.toml -> ", "-> " + (dir_ / "c32.toml").string()});
  }
  // 31 levels below the study are fine.
  Write("c31.toml", "y = 1\n");
  EXPECT_NO_THROW(StudyInput::Load((dir_ / "c0.toml").string()));
}

TEST_F(IncludeFiles, RefusesFoldersDevicesFifosAndProcEntries) {
  // Each of these used to read as an empty file, without end (/dev/zero) or block (a FIFO).
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {".", "it is a folder"},
      {"shared", "it is a folder"},
      {"/dev/zero", "not a regular file"},
      {"/dev/null", "not a regular file"},
      {"fifo", "not a regular file"},
      {"/proc/self/mem", "/proc or /sys"},
      {"/proc/self/status", "/proc or /sys"},
      {"", "file name is empty"},
  };
  for (const auto& [name, why] : cases) {
    const std::string study = Write("s.toml", "x = 1\ninclude = [\"" + name + "\"]\n");
    ExpectRejected([&] { StudyInput::Load(study); }, {"s.toml:2", "include", why});
  }
  // The study file itself goes through the same door.
  ExpectRejected([&] { StudyInput::Load((dir_ / "fifo").string()); }, {"not a regular file"});
  ExpectRejected([&] { StudyInput::Load(dir_.string()); }, {"it is a folder"});
}

TEST_F(IncludeFiles, RefusesAFileLargerThan16MiB) {
  const std::string big = Write("big.toml", "x = 1\n");
  fs::resize_file(big, 16u * 1024 * 1024 + 1);  // sparse: costs no disk
  const std::string study = Write("s.toml", "include = \"big.toml\"\n");
  ExpectRejected([&] { StudyInput::Load(study); },
                 {"s.toml:1", "include", "big.toml", "16777217 bytes", "16 MiB"});
}

TEST_F(IncludeFiles, RefusesANulInAFileName) {
  // Was cut at the NUL and loaded "shared/a.toml".
  Write("shared/a.toml", "x = 1\n");
  const std::string study = Write("s.toml", "include = \"shared/a.toml\\u0000.bak\"\n");
  ExpectRejected([&] { StudyInput::Load(study); },
                 {"s.toml:1", "include", "NUL character", "shared/a.toml\\x00.bak"});
  ExpectRejected([&] { StudyInput::Load(study + std::string(1, '\0') + "x"); }, {"NUL character"});
}

TEST_F(IncludeFiles, ALongIncludeNameIsCutInTheMessage) {
  // Found by the long fuzz: a 5000-character include name was echoed whole.
  const std::string study = Write("s.toml", "include = \"" + std::string(5000, 'z') + "\"\n");
  try {
    StudyInput::Load(study);
    ADD_FAILURE() << "expected a StudyFileError";
  } catch (const StudyFileError& e) {
    const std::string what = e.what();
    EXPECT_LT(what.size(), 600u) << what.substr(0, 600);
    EXPECT_NE(what.find("characters)"), std::string::npos) << what.substr(0, 600);
    EXPECT_NE(what.find("s.toml:1"), std::string::npos) << what.substr(0, 600);
  }
}

TEST(StudyInput, RefusesANulInANameOrAnArrayOfNames) {
  // A NUL in an output name cut the CSV header it went into.
  const auto in =
      StudyInput::Parse("name = \"rotor\\u0000speed\"\nnames = [\"a\", \"b\\u0000\"]\n", "n.toml");
  ExpectRejected([&] { in.Root().String("name"); },
                 {"n.toml:1:1", "name", "NUL character", "rotor\\x00speed"});
  ExpectRejected([&] { in.Root().Strings("names", {}); },
                 {"n.toml:2:1", "names", "entry 1", "NUL character"});
}

TEST(StudyInput, EchoedValuesAreTruncated) {
  // A 1 MB value used to be echoed whole in the message.
  const std::string huge(1 << 20, 'x');
  const auto in =
      StudyInput::Parse("kind = \"" + huge + "\"\nspeed_rpm = \"" + huge + "\"\n", "h.toml");
  for (int k = 0; k < 3; ++k) {
    try {
      if (k == 0) in.Root().Choice("kind", {"laminate", "floquet"});
      if (k == 1) in.Root().Quantity("speed_rpm", unit::kRpm, Range::Any());
      // The allowed names may come from the file too (found by the long fuzz: a load case).
      if (k == 2) in.Root().Choice("kind", {"laminate", huge + "y"});
      ADD_FAILURE() << "expected a StudyFileError";
    } catch (const StudyFileError& e) {
      const std::string what = e.what();
      EXPECT_LT(what.size(), 400u) << what.substr(0, 400);
      EXPECT_NE(what.find("(1048576 characters)"), std::string::npos) << what.substr(0, 400);
    }
  }
}

// results.json echoes every value read in SI; arrays of plain numbers and sweep axes written as
// arrays were missing (the fuzz's silent-change check found that a changed `damper = [...]` left
// the echo as it was).
TEST(StudyInput, ArraysOfNumbersAndArrayAxesAreEchoedInSI) {
  const auto in = StudyInput::Parse(
      "weights = [0.5, 2]\ndamper = [0, 0.003]\nspeed_rpm = [600, 1200]\n"
      "box = { load_torque_Nm = { from = 0, to = 10, count = 2 } }\n",
      "axes.toml");
  const Table t = in.Root();
  t.Numbers("weights", Range::Any());
  ReadAxis(t, "damper", unit::kDimensionless, Range::NonNegative(), "damper_cd");
  const GridAxis speed = ReadAxis(t, "speed_rpm", unit::kRpm, Range::NonNegative(), "speed_rad_s");
  ReadAxis(t.Subtable("box"), "load_torque_Nm", unit::kNewtonMetre, Range::NonNegative(),
           "load_torque_N_m");
  in.CheckAllKnown();
  const auto si = in.AsSI();
  ASSERT_TRUE(si.contains("weights")) << si.dump();
  EXPECT_EQ(si.at("weights"), nlohmann::json({0.5, 2.0}));
  ASSERT_TRUE(si.contains("damper")) << si.dump();
  EXPECT_EQ(si.at("damper"), nlohmann::json({0.0, 0.003}));
  ASSERT_TRUE(si.contains("speed_rad_s")) << si.dump();
  ASSERT_EQ(speed.values.size(), 2u);
  EXPECT_NEAR(si.at("speed_rad_s")[1].get<double>(), 1200 * 2 * M_PI / 60, 1e-12);
  EXPECT_NEAR(speed.values[1], 1200 * 2 * M_PI / 60, 1e-12);
  EXPECT_FALSE(si.contains("speed_rpm")) << si.dump();  // the SI key only, as for a Quantity
  EXPECT_EQ(si.at("box.load_torque_Nm.to").get<double>(), 10.0);
}

// A key a reader only checks for (Has, IsTable) and never reads passes the unknown-key check;
// UnreadKeys names it with its line (the `amb_pd = nan` defect: IsTable false, bearing dropped).
TEST(StudyInput, UnreadKeysNameWhatAReaderOnlyCheckedFor) {
  const auto in =
      StudyInput::Parse("a = 1\n[b]\npd = \"off\"\nx_m = 2\n[c]\n[[d]]\nz = 4\n", "unread.toml");
  const Table root = in.Root();
  root.Number("a", Range::Any());
  const Table b = root.Subtable("b");
  EXPECT_FALSE(b.IsTable("pd"));
  b.Quantity("x_m", unit::kMetre, Range::Any());
  EXPECT_TRUE(root.Has("c"));  // checked for, never read (an empty table: nothing else unknown)
  for (const Table& d : root.TableArray("d")) d.Number("z", Range::Any());
  in.CheckAllKnown();  // all known: the check that let the defect through
  const std::vector<std::string> unread = in.UnreadKeys();
  ASSERT_EQ(unread.size(), 2u);
  EXPECT_EQ(unread[0], "unread.toml:3:1: b.pd");
  EXPECT_EQ(unread[1].rfind("unread.toml:5:", 0), 0u) << unread[1];
  EXPECT_EQ(unread[1].substr(unread[1].size() - 3), ": c") << unread[1];
  // Read as a table, `c` is read; `pd` read as a string is too.
  root.Subtable("c");
  EXPECT_EQ(b.String("pd"), "off");
  EXPECT_TRUE(in.UnreadKeys().empty());
}

TEST(StudyInput, HashIsStableAndSensitive) {
  const auto a = StudyInput::Parse("x = 1\ny = 2\n", "a.toml");
  const auto b = StudyInput::Parse("y = 2\nx = 1\n", "b.toml");
  const auto c = StudyInput::Parse("x = 1\ny = 3\n", "c.toml");
  EXPECT_EQ(a.Hash(), b.Hash());
  EXPECT_NE(a.Hash(), c.Hash());
}

}  // namespace
}  // namespace design::study
