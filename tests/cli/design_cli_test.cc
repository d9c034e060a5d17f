// The `design` program end to end: exit codes, messages a user sees, the shipped laminate study,
// and Ctrl-C followed by --resume.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "files_and_commands.h"

namespace {

namespace fs = std::filesystem;

std::string Program() { return std::string(DESIGN_BINARY_DIR) + "/studies/design"; }
std::string SourceDir() { return DESIGN_SOURCE_DIR; }

using Outcome = design::testing::CommandOutcome;

Outcome RunDesign(const std::string& args) {
  return design::testing::RunCommand(Program() + " " + args);
}

std::string Read(const fs::path& p) { return design::testing::ReadFile(p); }

class DesignProgram : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(Program())) << Program();
    dir_ = design::testing::FreshDirForThisTest("design_cli_test");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::string Laminate() const { return SourceDir() + "/studies/laminate/fmc_table_5_1.toml"; }
  fs::path dir_;
};

TEST_F(DesignProgram, VersionAndList) {
  const Outcome v = RunDesign("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.output.find("design 0."), std::string::npos) << v.output;
  const Outcome l = RunDesign("list");
  EXPECT_EQ(l.exit_code, 0);
  EXPECT_NE(l.output.find("laminate"), std::string::npos) << l.output;
}

TEST_F(DesignProgram, ValidateAcceptsTheShippedStudy) {
  const Outcome o = RunDesign("validate " + Laminate());
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("valid laminate study"), std::string::npos) << o.output;
}

TEST_F(DesignProgram, RejectsBadFilesBeforeComputingWithExitCode1) {
  struct Case {
    std::string text;
    std::vector<std::string> expected;
  };
  const std::string ply =
      "[ply]\ndensity_kg_m3 = 1650\nlongitudinal_modulus_GPa = 115\n"
      "transverse_modulus_GPa = 0.275\nshear_modulus_GPa = 0.25\nmajor_poisson_ratio = 0.38\n";
  const std::string rest =
      "[layup]\nangles_deg = [45, -45]\nply_thickness_mm = 0.772\n"
      "[tube]\nouter_diameter_m = 0.1143\nlength_m = 6.667\n";
  const std::vector<Case> cases = {
      {"kind = \"laminat\"\n", {"bad.toml:1:1", "kind", "\"laminat\" is not allowed", "laminate"}},
      {"kind = \"laminate\"\n" + ply + rest + "colour = 3\n",
       {"bad.toml:", "unknown key", "colour"}},
      {"kind = \"laminate\"\n" + ply +
           "[layup]\nangles_deg = [45, 120]\nply_thickness_mm = 0.772\n"
           "[tube]\nouter_diameter_m = 0.1143\nlength_m = 6.667\n",
       {"bad.toml:9:1", "layup.angles_deg", "entry 1 = 120", "[-90, 90]"}},
      {"kind = \"laminate\"\n" + ply + rest + "[damping]\nreference_frequency_Hz = 0\n",
       {"damping.reference_frequency_Hz", "out of range", "[0.001, 1000000]", "hertz"}},
      {"kind = \"laminate\"\n" + ply +
           "[layup]\nangles_deg = [45]\nply_thickness_mm = 60\n"
           "[tube]\nouter_diameter_m = 0.1143\nlength_m = 6.667\n",
       {"tube.outer_diameter_m"}},
      {"kind = \"laminate\"\n[ply]\ndensity_kg_m3 = 1650\nlongitudinal_modulus_GPa = 0.2\n"
       "transverse_modulus_GPa = 0.275\nshear_modulus_GPa = 0.25\nmajor_poisson_ratio = 5\n" +
           rest,
       {"ply.major_poisson_ratio", "sqrt"}},
  };
  for (const auto& c : cases) {
    const std::string file = Write("bad.toml", c.text);
    for (const char* verb : {"validate ", "run --no-plots --out out_bad "}) {
      const Outcome o = RunDesign(verb + file);
      EXPECT_EQ(o.exit_code, 1) << verb << "\n" << c.text << "\n" << o.output;
      for (const auto& e : c.expected) {
        EXPECT_NE(o.output.find(e), std::string::npos) << "expected '" << e << "' in:\n"
                                                       << o.output;
      }
    }
    EXPECT_FALSE(fs::exists(fs::path("out_bad") / "results.json"));
  }
}

TEST_F(DesignProgram, RejectsBadCommandLinesWithExitCode2) {
  EXPECT_EQ(RunDesign("run " + Laminate() + " --shard 3/2").exit_code, 2);
  EXPECT_EQ(RunDesign("run " + Laminate() + " --threads 0").exit_code, 2);
  EXPECT_EQ(RunDesign("frobnicate").exit_code, 2);
  EXPECT_EQ(RunDesign("run " + Laminate() + " --plot-format eps").exit_code, 2);
  // CLI11 alone read these as 16 and 10 threads.
  for (const char* threads : {"0x10", "1e1", "+4"}) {
    const Outcome o = RunDesign("run " + Laminate() + " --threads '" + threads + "' --out " +
                                (dir_ / "t").string());
    EXPECT_EQ(o.exit_code, 2) << threads << "\n" << o.output;
    EXPECT_NE(o.output.find("decimal"), std::string::npos) << o.output;
  }
  EXPECT_FALSE(fs::exists(dir_ / "t"));
  // An empty output folder is a command-line error (it exited 1, as bad input).
  EXPECT_EQ(RunDesign("run " + Laminate() + " --out ''").exit_code, 2);
  EXPECT_EQ(RunDesign("merge " + Laminate() + " a b --out ''").exit_code, 2);
  // An unknown verb is named, and the verbs are listed.
  const Outcome bogus = RunDesign("bogus");
  EXPECT_EQ(bogus.exit_code, 2);
  for (const char* e : {"unknown command 'bogus'", "run", "validate", "list", "merge"}) {
    EXPECT_NE(bogus.output.find(e), std::string::npos) << e << " in\n" << bogus.output;
  }
}

TEST_F(DesignProgram, KeysListsTheKeysOfAKindFromItsShippedStudies) {
  const Outcome o = RunDesign("keys laminate");
  EXPECT_EQ(o.exit_code, 0) << o.output;
  for (const char* e : {"laminate/fmc_table_5_1.toml", "is missing here", "[ply]", "density_kg_m3",
                        "kilograms per cubic metre", "[temperature]", "nominal_temperature_degF",
                        "degrees Fahrenheit (absolute)"}) {
    EXPECT_NE(o.output.find(e), std::string::npos) << e << " in\n" << o.output;
  }
  // Without a kind: the kinds, every registered one.
  const Outcome kinds = RunDesign("keys");
  EXPECT_EQ(kinds.exit_code, 0) << kinds.output;
  for (const char* e :
       {"design keys KIND", "laminate", "rotordynamics", "floquet", "ncv_stability",
        "amb_frequency_response", "amb_ncv_robust", "pid_optimization", "design_optimization"}) {
    EXPECT_NE(kinds.output.find(e), std::string::npos) << e << " in\n" << kinds.output;
  }
  // An unknown kind is a command-line error that names the kinds.
  const Outcome bad = RunDesign("keys lamnate");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  for (const char* e :
       {"unknown study kind \"lamnate\"", "the kinds are", "laminate", "amb_frequency_response"}) {
    EXPECT_NE(bad.output.find(e), std::string::npos) << e << " in\n" << bad.output;
  }
  // A folder of studies of one's own.
  Write("mine.toml", Read(Laminate()));
  const Outcome mine = RunDesign("keys laminate --studies " + dir_.string());
  EXPECT_EQ(mine.exit_code, 0) << mine.output;
  EXPECT_NE(mine.output.find("mine.toml"), std::string::npos) << mine.output;
  EXPECT_EQ(RunDesign("keys floquet --studies " + dir_.string()).exit_code, 2);
}

TEST_F(DesignProgram, HelpShowsTheDefaults) {
  const Outcome o = RunDesign("run --help");
  EXPECT_EQ(o.exit_code, 0) << o.output;
  // The thread count, the output folder and the shard, each on its line with its default.
  const auto line_of = [&](const std::string& option) {
    const auto at = o.output.find(option);
    if (at == std::string::npos) return std::string();
    return o.output.substr(at, o.output.find('\n', at) - at);
  };
  EXPECT_NE(line_of("--threads").find("=1"), std::string::npos) << o.output;
  EXPECT_NE(line_of("--out").find("=out"), std::string::npos) << o.output;
  EXPECT_NE(line_of("--shard").find("=0/1"), std::string::npos) << o.output;
}

TEST_F(DesignProgram, SigtermStopsAPhaseOutsideASweepWithExitCode3) {
  // The AH-64 rotordynamics study runs no sweep: SIGTERM used to be ignored until it had
  // finished (about 20 s) and exited 0.
  const std::string study = SourceDir() + "/studies/rotordynamics/ah64_config1.toml";
  const fs::path out = dir_ / "rd";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string log = (dir_ / "rd.log").string();
    std::freopen(log.c_str(), "w", stderr);
    std::freopen(log.c_str(), "a", stdout);
    execl(Program().c_str(), "design", "run", study.c_str(), "--no-plots", "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  usleep(300000);
  const auto t0 = std::chrono::steady_clock::now();
  kill(child, SIGTERM);
  int status = 0;
  waitpid(child, &status, 0);
  const double waited_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(status)) << Read(dir_ / "rd.log");
  EXPECT_EQ(WEXITSTATUS(status), 3) << Read(dir_ / "rd.log");
  EXPECT_LT(waited_s, 6.0);
  EXPECT_NE(Read(dir_ / "rd.log").find("interrupted"), std::string::npos) << Read(dir_ / "rd.log");
  EXPECT_FALSE(fs::exists(out / "results.json"));
}

TEST_F(DesignProgram, LaminateStudyWritesConsistentResults) {
  const fs::path out = dir_ / "lam";
  const Outcome o =
      RunDesign("run " + Laminate() + " --no-plots --threads 2 --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const auto j = nlohmann::json::parse(Read(out / "results.json"));
  const auto& nominal = j.at("results").at("nominal_layup");
  const double E = nominal.at("equivalent_isotropic").at("youngs_modulus_Pa");
  const double G = nominal.at("equivalent_isotropic").at("shear_modulus_Pa");
  // Inputs are echoed in SI: 0.772 mm plies, 115 GPa, and the 85 °F nominal in kelvin.
  const auto& si = j.at("inputs").at("si");
  EXPECT_DOUBLE_EQ(si.at("layup.ply_thickness_m").get<double>(), 0.772e-3);
  EXPECT_DOUBLE_EQ(si.at("ply.longitudinal_modulus_Pa").get<double>(), 115e9);
  EXPECT_NEAR(si.at("temperature.nominal_temperature_K").get<double>(), 302.5944, 1e-4);

  // Invariant: the sweep row at the nominal ±45° equals the nominal layup.
  std::istringstream sweep(Read(out / "ply_angle_sweep.csv"));
  std::string line, header;
  while (std::getline(sweep, header) && header[0] == '#') {
  }
  bool found = false;
  while (std::getline(sweep, line)) {
    double angle, e, e_free, e_hoop, g;
    std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &angle, &e, &e_free, &e_hoop, &g);
    if (std::abs(angle - M_PI / 4) < 1e-12) {
      EXPECT_NEAR(e / E - 1, 0, 1e-12);
      EXPECT_NEAR(g / G - 1, 0, 1e-12);
      found = true;
    }
  }
  EXPECT_TRUE(found) << "no 45° row in the sweep";

  // The temperature table follows Eq. 5.3 with the input sensitivities: E changes by
  // −0.0625 %/°F, so at +100 °F E/En = 0.9375; G by −0.002 %/°F → 0.998; ξ by +12.5 %.
  std::istringstream temp(Read(out / "temperature.csv"));
  while (std::getline(temp, header) && header[0] == '#') {
  }
  std::string last;
  while (std::getline(temp, line)) last = line;
  double dT, e, g, xi;
  std::sscanf(last.c_str(), "%lf,%lf,%lf,%lf", &dT, &e, &g, &xi);
  const double xi_n = nominal.at("equivalent_isotropic").at("stiffness_damping_s");
  constexpr double kTol = 1e-12;
  EXPECT_NEAR(dT, 100.0 * 5.0 / 9.0, kTol);
  EXPECT_NEAR(e / E, 1 - 0.0625, kTol);
  EXPECT_NEAR(g / G, 1 - 0.002, kTol);
  EXPECT_NEAR(xi / xi_n, 1 + 0.125, kTol);
}

TEST_F(DesignProgram, InterruptThenResumeMatchesAnUninterruptedRun) {
  // A 2-D ply-angle map big enough (≈40k layups) to interrupt half way.
  std::string text = Read(Laminate());
  text = text.substr(0, text.find("[sweep]"));
  text +=
      "[sweep]\nplies = [0, 1]\nangle_deg = { from = 0, to = 90, count = 200 }\n"
      "plies_2 = [2, 3]\nangle_2_deg = { from = 0, to = 90, count = 200 }\n";
  const std::string study = Write("map.toml", text);
  const fs::path whole = dir_ / "whole", cut = dir_ / "cut";
  ASSERT_EQ(RunDesign("run " + study + " --no-plots --threads 2 --out " + whole.string()).exit_code,
            0);

  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string log = (dir_ / "cut.log").string();
    std::freopen(log.c_str(), "w", stderr);
    std::freopen(log.c_str(), "a", stdout);
    execl(Program().c_str(), "design", "run", study.c_str(), "--no-plots", "--threads", "2",
          "--out", cut.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const fs::path journal = cut / "journal-ply_angles.jsonl";
  for (int i = 0; i < 5000; ++i) {
    if (fs::exists(journal) && fs::file_size(journal) > 200000) break;
    usleep(1000);
  }
  kill(child, SIGINT);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3) << Read(dir_ / "cut.log");
  EXPECT_NE(Read(dir_ / "cut.log").find("--resume"), std::string::npos) << Read(dir_ / "cut.log");
  EXPECT_FALSE(fs::exists(cut / "results.json"));

  const Outcome resumed =
      RunDesign("run " + study + " --no-plots --threads 1 --resume --out " + cut.string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resuming"), std::string::npos) << resumed.output;
  EXPECT_EQ(Read(cut / "ply_angle_sweep.csv"), Read(whole / "ply_angle_sweep.csv"));
}

TEST_F(DesignProgram, AFailedJournalWriteStopsAtOnceWithExitCode4AndResumes) {
  // A full disk, injected as a file-size limit (EFBIG, like ENOSPC, needs no root): the failed
  // journal writes went unnoticed until a later file failed.
  std::string text = Read(Laminate());
  text = text.substr(0, text.find("[sweep]"));
  text +=
      "[sweep]\nplies = [0, 1]\nangle_deg = { from = 0, to = 90, count = 60 }\n"
      "plies_2 = [2, 3]\nangle_2_deg = { from = 0, to = 90, count = 60 }\n";
  const std::string study = Write("map.toml", text);
  const fs::path whole = dir_ / "whole", cut = dir_ / "cut";
  ASSERT_EQ(RunDesign("run " + study + " --no-plots --out " + whole.string()).exit_code, 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string log = (dir_ / "cut.log").string();
    std::freopen(log.c_str(), "w", stderr);
    std::freopen(log.c_str(), "a", stdout);
    std::signal(SIGXFSZ, SIG_IGN);  // a write past the limit then fails with EFBIG
    const rlimit limit{20000, 20000};
    setrlimit(RLIMIT_FSIZE, &limit);
    execl(Program().c_str(), "design", "run", study.c_str(), "--no-plots", "--out", cut.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  waitpid(child, &status, 0);
  const std::string log = Read(dir_ / "cut.log");
  ASSERT_TRUE(WIFEXITED(status)) << log;
  EXPECT_EQ(WEXITSTATUS(status), 4) << log;
  EXPECT_NE(log.find("cannot write journal"), std::string::npos) << log;
  EXPECT_NE(log.find("journal-ply_angles.jsonl"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(cut / "ply_angle_sweep.csv"));
  EXPECT_LE(fs::file_size(cut / "journal-ply_angles.jsonl"), 20000u);
  const Outcome resumed = RunDesign("run " + study + " --no-plots --resume --out " + cut.string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_EQ(Read(cut / "ply_angle_sweep.csv"), Read(whole / "ply_angle_sweep.csv"));
}

TEST_F(DesignProgram, RefusesAnOutputFolderThatHoldsNothingOfThisStudy) {
  fs::create_directories(dir_ / "busy");
  std::ofstream(dir_ / "busy" / "notes.txt") << "mine\n";
  const Outcome o =
      RunDesign("run " + Laminate() + " --no-plots --out " + (dir_ / "busy").string());
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("not empty"), std::string::npos) << o.output;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "busy"), fs::directory_iterator{}), 1);
}

TEST_F(DesignProgram, FloquetStudyPutsMathieuTransitionMultipliersOnTheUnitCircle) {
  // A&S Table 20.1: a0(q = 1) = -0.45513860 is a transition value, so rho(Phi) = 1.
  const fs::path out = dir_ / "mathieu";
  const Outcome o = RunDesign("run " + SourceDir() + "/studies/floquet/mathieu_transition.toml " +
                              "--no-plots --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const auto j = nlohmann::json::parse(Read(out / "results.json")).at("results");
  constexpr double kTableDigits = 1e-7;  // a0 is quoted to 8 digits
  EXPECT_NEAR(j.at("spectral_radius").get<double>(), 1.0, kTableDigits);
  EXPECT_EQ(j.at("verdict"), "marginal");
}

TEST_F(DesignProgram, FloquetStudyDampingShiftsTheExponentByHalfC) {
  // x'' + c x' + (a - 2q cos 2t) x = 0 maps by x = exp(-ct/2) y to y'' + (a - c^2/4 - 2q cos 2t) y
  // = 0: every exponent of the damped system is that of the shifted undamped one minus c/2.
  const double a = 1.0, q = 0.5, c = 0.2;
  auto study = [&](double damping, double stiffness) {
    char text[512];
    std::snprintf(text, sizeof text,
                  "kind = \"floquet\"\n[system]\nperiod_s = 3.141592653589793\n"
                  "A_mean = [[0.0, 1.0], [%.17g, %.17g]]\n[[system.A_harmonics]]\norder = 1\n"
                  "cosine = [[0.0, 0.0], [%.17g, 0.0]]\n",
                  -stiffness, -damping, 2 * q);
    return std::string(text);
  };
  const std::string damped = Write("damped.toml", study(c, a));
  const std::string shifted = Write("shifted.toml", study(0.0, a - c * c / 4));
  ASSERT_EQ(RunDesign("run " + damped + " --no-plots --out " + (dir_ / "d").string()).exit_code, 0);
  ASSERT_EQ(RunDesign("run " + shifted + " --no-plots --out " + (dir_ / "s").string()).exit_code,
            0);
  const double lambda_d = nlohmann::json::parse(Read(dir_ / "d" / "results.json"))
                              .at("results")
                              .at("max_real_exponent_per_s");
  const double lambda_s = nlohmann::json::parse(Read(dir_ / "s" / "results.json"))
                              .at("results")
                              .at("max_real_exponent_per_s");
  constexpr double kExponentTolerance = 1e-8;  // multipliers converged to 1e-8 over T = pi
  EXPECT_GT(lambda_s, 0.1);                    // inside the first instability tongue
  EXPECT_NEAR(lambda_d, lambda_s - c / 2, kExponentTolerance);
}

TEST_F(DesignProgram, RotordynamicsStudyReproducesPinnedPinnedTubeFrequencies) {
  // A pinned-pinned aluminium tube (the AH-64 section), Euler-Bernoulli elements:
  // f_n = (n^2 pi / 2 L^2) sqrt(E I / rho A), each twice (two lateral planes).
  const double L = 3.335, od = 0.1143, t = 1.651e-3, E = 75e9, rho = 2800;
  const std::string text =
      "kind = \"rotordynamics\"\n[driveline]\nelement = \"euler_bernoulli\"\n"
      "[[driveline.materials]]\nname = \"al\"\ndensity_kg_m3 = 2800\nyoungs_modulus_GPa = 75\n"
      "shear_modulus_GPa = 27\n[[driveline.segments]]\nname = \"tube\"\nstart_m = 0\n"
      "length_m = 3.335\nouter_diameter_m = 0.1143\nwall_mm = 1.651\nmaterial = \"al\"\n"
      "elements = 16\n[[driveline.constraints]]\nsegment = \"tube\"\nx_m = 0\n"
      "dofs = [\"axial\", \"lateral_y\", \"lateral_z\", \"torsion\"]\n"
      "[[driveline.constraints]]\nsegment = \"tube\"\nx_m = 3.335\n"
      "dofs = [\"lateral_y\", \"lateral_z\"]\n[modes]\ncount = 6\n";
  const std::string file = Write("tube.toml", text);
  const fs::path out = dir_ / "tube";
  const Outcome o = RunDesign("run " + file + " --no-plots --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const auto f = nlohmann::json::parse(Read(out / "results.json"))
                     .at("results")
                     .at("modes")
                     .at("undamped_frequencies_Hz");
  const double ro = od / 2, ri = ro - t;
  const double A = M_PI * (ro * ro - ri * ri), I = M_PI / 4 * (std::pow(ro, 4) - std::pow(ri, 4));
  const double f1 = M_PI / (2 * L * L) * std::sqrt(E * I / (rho * A));
  // Lateral modes 1, 1, 2, 2 (the first torsion mode of a fixed-free tube, c/(4L) ~ 233 Hz,
  // lies above the second bending pair at 4 f1 ~ 187 Hz).
  // Cubic Hermite elements converge as (k h)^4 with k h = n pi / 16 for mode n: the bound
  // (k h)^4 / 500 is 3.0e-6 for mode 1 and 4.9e-5 for mode 2.
  const double expected[] = {f1, f1, 4 * f1, 4 * f1};
  for (int i = 0; i < 4; ++i) {
    const double kh = (i / 2 + 1) * M_PI / 16;
    const double mesh_tolerance = std::pow(kh, 4) / 500;
    EXPECT_NEAR(f.at(i).get<double>() / expected[i] - 1, 0, mesh_tolerance) << "mode " << i + 1;
  }
}

}  // namespace
