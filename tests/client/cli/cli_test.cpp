// The `vfreg` binary end to end on a generated phantom, as scripts drive it: files in, files and
// JSON reports out, and the documented exit codes.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include "flat_patch.hpp"
#include "support/command.hpp"
#include "support/files.hpp"
#include "vfreg/geometry/io/io.hpp"
#include "vfreg/geometry/mesh_closest_point.hpp"
#include "vfreg/geometry/polyline.hpp"
#include "vfreg/phantom/family.hpp"

namespace {

namespace fs = std::filesystem;

int vfreg(const std::string& args) {
  const std::string cmd = std::string(VFREG_CLI) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

using vfreg::testing::read_json;

// The --json fit check's shape: every key, numbers or null.
void expect_fit_check_object(const nlohmann::json& f) {
  ASSERT_TRUE(f.is_object()) << f;
  for (const char* k :
       {"verdict", "residual_mm", "inlier_fraction", "roughness_mm", "runner_up", "reason"})
    EXPECT_TRUE(f.contains(k)) << k << " missing from " << f;
  for (const char* k : {"residual_mm", "inlier_fraction", "roughness_mm"})
    EXPECT_TRUE(f[k].is_number() || f[k].is_null()) << k << ": " << f[k];
  EXPECT_TRUE(f["runner_up"].is_null() ||
              (f["runner_up"].contains("score_gap") && f["runner_up"].contains("curve_shift_mm")))
      << f["runner_up"];
  EXPECT_TRUE(f["reason"].is_string());
}

class Cli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("vfreg_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    ASSERT_EQ(vfreg("phantom --out-dir " + dir_.string() + " --seed 3"), 0);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string p(const std::string& name) { return (dir_ / name).string(); }
  static fs::path dir_;
};
fs::path Cli::dir_;

TEST_F(Cli, PhantomWritesEveryFile) {
  for (const char* f :
       {"model.stl", "model_points.ply", "curve_model.csv", "laser_scan.ply",
        "curve_digitized.mrk.json", "exploration.ply", "curve_truth.csv", "model_points_truth.ply",
        "phantom.json", "tissue.stl", "laser_scan_deformed.csv", "curve_truth_digitized.csv"}) {
    EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  }
  EXPECT_EQ(read_json(dir_ / "phantom.json")["seed"], 3);
  EXPECT_GT(vfreg::geometry::read_point_set(p("exploration.ply")).normals.rows(), 0);
  // The moved tissue carries the true curve and the dense scan of it; the digitized truth lies
  // along the true curve within the digitizer's noise (0.1 mm).
  const vfreg::geometry::MeshClosestPoint tissue(vfreg::geometry::read_mesh(p("tissue.stl")));
  const vfreg::geometry::Points truth = vfreg::geometry::read_curve(p("curve_truth.csv"));
  for (Eigen::Index i = 0; i < truth.rows(); i += 50)
    EXPECT_LT(tissue.closest(truth.row(i).transpose()).distance, 0.05);  // 1 mm cells' chords
  const vfreg::geometry::PointSet dense =
      vfreg::geometry::read_point_set(p("laser_scan_deformed.csv"));
  EXPECT_EQ(dense.size(), 20000);
  double sq = 0.0;
  for (Eigen::Index i = 0; i < dense.size(); ++i)
    sq += std::pow(tissue.closest(dense.points.row(i).transpose()).distance, 2);
  EXPECT_NEAR(std::sqrt(sq / dense.size()), 0.1, 0.02);  // 0.1 mm a coordinate: 0.1 along n
  const vfreg::geometry::Points dig = vfreg::geometry::read_curve(p("curve_truth_digitized.csv"));
  for (Eigen::Index i = 0; i < dig.rows(); ++i)
    EXPECT_LT(vfreg::geometry::closest_point_on_polyline(truth, dig.row(i).transpose()).distance,
              0.6);
}

// --stop-after: the registration as it stood after K iterations, counted over DReg's stages.
TEST_F(Cli, RegisterStopsAfterTheIterationItIsTold) {
  const std::string args = "register --fixed " + p("exploration.ply") + " --moving " +
                           p("model_points.ply") + " --out " + p("stopped.ply") + " --report ";
  ASSERT_EQ(vfreg(args + p("stop3.json") + " --stop-after 3"), 0);
  const auto r = read_json(dir_ / "stop3.json");
  EXPECT_EQ(r["stats"]["iterations"], 3);
  EXPECT_EQ(r["stats"]["termination"], "cancelled");
  EXPECT_EQ(r["last_stage"], "rigid");
  EXPECT_EQ(r["stop_after"], 3);
  EXPECT_EQ(vfreg::geometry::read_point_set(p("stopped.ply")).size(), r["moving_points"]);
  // Over the wire a cancelled call returns nothing: refused as a usage error before any work.
  EXPECT_EQ(vfreg("--server 127.0.0.1:1 " + args + p("stop_remote.json") + " --stop-after 3"), 2);
}

// eps_gt of points lying exactly on a cubic (which a degree-10 Bernstein curve holds) is zero;
// too few points for the degree is a bad input, named.
TEST_F(Cli, EvalFitOfPointsOnAPolynomialIsZero) {
  {
    std::ofstream out(p("cubic.csv"));
    out << "x,y,z\n";
    for (int i = 0; i <= 40; ++i) {
      const double t = i / 40.0;
      out << 50 * t << "," << 20 * t * t << "," << 10 * t * t * t << "\n";
    }
  }
  ASSERT_EQ(vfreg("eval fit --points " + p("cubic.csv") + " --out-curve " + p("cubic_fit.csv") +
                  " --report " + p("fit.json")),
            0);
  const auto r = read_json(dir_ / "fit.json");
  EXPECT_LT(r["eps_gt_mm"].get<double>(), 1e-3);
  EXPECT_EQ(r["samples"], 41);
  EXPECT_GT(vfreg::geometry::read_curve(p("cubic_fit.csv")).rows(), 100);  // 0.5 mm spacing
  std::ofstream(p("five.csv")) << "0,0,0\n1,0,0\n2,1,0\n3,1,1\n4,2,1\n";
  EXPECT_EQ(vfreg("eval fit --points " + p("five.csv")), 3);
}

TEST_F(Cli, RegisterWarpsTheCurveAndEvalScoresIt) {
  ASSERT_EQ(
      vfreg("register --fixed " + p("exploration.ply") + " --moving " + p("model_points.ply") +
            " --apply " + p("curve_model.csv") + " --apply-out " + p("curve_updated.csv") +
            " --out " + p("moved.ply") + " --report " + p("register.json")),
      0);
  const auto report = read_json(dir_ / "register.json");
  EXPECT_EQ(report["stats"]["transform"], "rigid+nonrigid+rigid");
  expect_fit_check_object(report["fit_check"]);
  EXPECT_GT(report["stats"]["iterations"].get<int>(), 1);
  EXPECT_EQ(report["moving_points"], vfreg::geometry::read_point_set(p("moved.ply")).size());
  ASSERT_EQ(vfreg("eval curve --curve " + p("curve_updated.csv") + " --truth " +
                  p("curve_truth.csv") + " --report " + p("eval.json") + " --json"),
            0);
  const double updated = read_json(dir_ / "eval.json")["eps_o_mm"];
  ASSERT_EQ(vfreg("eval curve --curve " + p("curve_model.csv") + " --truth " +
                  p("curve_truth.csv") + " --report " + p("eval_before.json")),
            0);
  const double before = read_json(dir_ / "eval_before.json")["eps_o_mm"];
  EXPECT_LT(updated, 1.0);
  EXPECT_GT(before, 5.0);
}

TEST_F(Cli, ModelCreateRefusesACurveInAnotherFrame) {
  // The digitized curve without its laser scan: exit 3, the server's message, no model.
  const std::string store = " --store " + p("store_frame"), out = p("frame.txt");
  const std::string cmd = std::string(VFREG_CLI) + " model create far --mesh " + p("model.stl") +
                          " --curve " + p("curve_digitized.mrk.json") + store + " > " + out +
                          " 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 3);
  std::ifstream in(out);
  const std::string said((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(said.find("curve_digitized: its median distance to the mesh surface is "),
            std::string::npos)
      << said;
  EXPECT_NE(said.find("the curve is not in the mesh's frame: give the laser scan it was "
                      "digitized with"),
            std::string::npos)
      << said;
  EXPECT_NE(vfreg("model show far" + store), 0);  // no such model
  // A looser bound (a noisy digitizer's) takes the same curve.
  EXPECT_EQ(vfreg("model create far --mesh " + p("model.stl") + " --curve " +
                  p("curve_digitized.mrk.json") + " --max-curve-distance-mm 50" + store),
            0);
  EXPECT_EQ(vfreg("model show far" + store), 0);
}

TEST_F(Cli, ModelAndFixtureThroughTheStore) {
  const std::string store = " --store " + p("store");
  ASSERT_EQ(
      vfreg("model create liver --mesh " + p("model.stl") + " --laser-scan " + p("laser_scan.ply") +
            " --curve " + p("curve_digitized.mrk.json") + " --report " + p("model.json") + store),
      0);
  EXPECT_GT(read_json(dir_ / "model.json")["model"]["points"].get<int>(), 2000);
  EXPECT_EQ(vfreg("model create liver --mesh " + p("model.stl") + " --curve " +
                  p("curve_model.csv") + store),
            3);  // exists
  ASSERT_EQ(vfreg("fixture update liver --scan " + p("exploration.ply") + " --out-curve " +
                  p("curve_v1.csv") + " --out-mesh " + p("mesh_v1.ply") + " --out-confidence " +
                  p("error_v1.txt") + " --report " + p("update.json") + store),
            0);
  const auto update_report = read_json(dir_ / "update.json");
  EXPECT_EQ(update_report["version"], 1);
  expect_fit_check_object(update_report["fit_check"]);
  EXPECT_EQ(update_report["fit_check"]["verdict"], "ok");  // the phantom's scan singles it out
  // One estimated error per curve sample, in the curve's order; the report carries the same.
  const std::vector<double> errors = vfreg::testing::read_values(p("error_v1.txt"));
  ASSERT_EQ(errors.size(),
            static_cast<std::size_t>(vfreg::geometry::read_curve(p("curve_v1.csv")).rows()));
  const auto reported = update_report["confidence"]["curve_mm"].get<std::vector<double>>();
  ASSERT_EQ(reported.size(), errors.size());
  for (std::size_t i = 0; i < errors.size(); ++i) {
    EXPECT_GE(errors[i], 0.1);  // the estimate's floor
    EXPECT_NEAR(errors[i], reported[i], 1e-4);
  }
  ASSERT_EQ(vfreg("eval curve --curve " + p("curve_v1.csv") + " --truth " + p("curve_truth.csv") +
                  " --report " + p("eval_v1.json")),
            0);
  EXPECT_LT(read_json(dir_ / "eval_v1.json")["eps_o_mm"].get<double>(), 1.0);
  // A second update is version 2; get fetches either, and the mesh keeps its faces.
  ASSERT_EQ(vfreg("fixture update liver --scan " + p("exploration.ply") + store), 0);
  ASSERT_EQ(vfreg("fixture get liver --version 1 --out-curve " + p("curve_v1b.csv") +
                  " --out-confidence " + p("error_v1b.txt") + store),
            0);
  EXPECT_EQ(vfreg::testing::read_values(p("error_v1b.txt")), errors);
  EXPECT_EQ(vfreg::geometry::read_curve(p("curve_v1b.csv")),
            vfreg::geometry::read_curve(p("curve_v1.csv")));
  EXPECT_EQ(vfreg::geometry::read_mesh(p("mesh_v1.ply")).faces,
            vfreg::geometry::read_mesh(p("model.stl")).faces);
  EXPECT_EQ(vfreg("fixture get liver --version 3" + store), 3);
  EXPECT_EQ(vfreg("model show liver" + store + " --json"), 0);
  // The model's own geometry: P_a (with normals) and C_a, as the store holds them.
  ASSERT_EQ(vfreg("model show liver" + store + " --out-points " + p("Pa.csv") + " --out-curve " +
                  p("Ca.csv")),
            0);
  const vfreg::geometry::PointSet Pa = vfreg::geometry::read_point_set(p("Pa.csv"));
  EXPECT_EQ(Pa.size(), read_json(dir_ / "model.json")["model"]["points"].get<int>());
  EXPECT_EQ(Pa.normals.rows(), Pa.size());
  EXPECT_EQ(vfreg::geometry::read_curve(p("Ca.csv")).rows(),
            read_json(dir_ / "model.json")["model"]["curve_points"].get<int>());
  EXPECT_EQ(vfreg("model list" + store), 0);
  EXPECT_EQ(vfreg("model create ../escape --mesh " + p("model.stl") + " --curve " +
                  p("curve_model.csv") + store),
            2);
  EXPECT_EQ(vfreg("fixture update nosuch --scan " + p("exploration.ply") + store), 3);
  EXPECT_EQ(vfreg("model delete liver" + store), 0);
  EXPECT_EQ(vfreg("model show liver" + store), 3);
}

// In process a batch's version is provisional too (cold: the store keeps no pose to warm from),
// in the text, --json and what `fixture get` reads back from the store.
TEST_F(Cli, AProvisionalUpdateInProcessIsMarkedAndStoredSo) {
  const std::string store = " --store " + p("provisional_store");
  ASSERT_EQ(
      vfreg("model create m --mesh " + p("model.stl") + " --curve " + p("curve_model.csv") + store),
      0);
  ASSERT_EQ(vfreg("fixture update m --provisional --scan " + p("exploration.ply") + " --report " +
                  p("provisional.json") + store),
            0);
  const auto report = read_json(dir_ / "provisional.json");
  EXPECT_EQ(report["version"], 1);
  EXPECT_EQ(report["provisional"], true);
  int code = -1;
  const std::string got =
      vfreg::testing::run_command(std::string(VFREG_CLI) + " fixture get m --json" + store, &code);
  ASSERT_EQ(code, 0) << got;
  EXPECT_EQ(nlohmann::json::parse(got)["provisional"], true) << got;
  const std::string text =
      vfreg::testing::run_command(std::string(VFREG_CLI) + " fixture get m" + store, &code);
  EXPECT_NE(text.find("model 'm' fixture version 1 (provisional): VF curve"), std::string::npos)
      << text;
}

// A flat square patch scanned on a larger flat plane (flat_patch.hpp): the version is suspect.
// --strict exits 7 once every output is written; without, 0; either way the verdict is printed, and
// `fixture get` gives the stored one.
TEST_F(Cli, AFlatPatchOfAPlaneIsSuspectAndStrictExitsSeven) {
  vfreg::testing::write_flat_patch_files(dir_);
  const std::string store = " --store " + p("store_plane");
  ASSERT_EQ(vfreg("model create plane --mesh " + p("plane.stl") + " --curve " +
                  p("plane_curve.csv") + store),
            0);
  const std::string update = std::string(VFREG_CLI) + " fixture update plane --scan " +
                             p("patch.ply") + store + " --out-curve " + p("patch_curve.csv");
  int code = -1;
  const std::string json_out =
      vfreg::testing::run_command("(" + update + " --strict --json --report " + p("patch.json") +
                                      " 2>" + p("strict_err.txt") + ")",
                                  &code);
  EXPECT_EQ(code, 7) << json_out;
  EXPECT_TRUE(fs::exists(p("patch_curve.csv")));
  const auto report = read_json(dir_ / "patch.json");
  EXPECT_EQ(nlohmann::json::parse(json_out), report);
  expect_fit_check_object(report["fit_check"]);
  EXPECT_EQ(report["fit_check"]["verdict"], "suspect");
  EXPECT_FALSE(report["fit_check"]["reason"].get<std::string>().empty());
  const std::string said = vfreg::testing::read_text(p("strict_err.txt"));
  EXPECT_NE(said.find("vfreg: --strict: the fit check says suspect"), std::string::npos) << said;
  // Without --strict: exit 0, the verdict on its own line; the version was stored either way.
  const std::string text = vfreg::testing::run_command(update, &code);
  EXPECT_EQ(code, 0) << text;
  EXPECT_NE(text.find("fixture version 2:"), std::string::npos) << text;
  EXPECT_NE(text.find("\n  fit check: suspect"), std::string::npos) << text;
  const std::string got = vfreg::testing::run_command(
      std::string(VFREG_CLI) + " fixture get plane --version 1 --json" + store, &code);
  EXPECT_EQ(code, 0) << got;
  EXPECT_EQ(nlohmann::json::parse(got)["fit_check"], report["fit_check"]);
  const std::string line =
      vfreg::testing::run_command(std::string(VFREG_CLI) + " fixture get plane" + store, &code);
  EXPECT_NE(line.find("  fit check: suspect"), std::string::npos) << line;
  // Register alike: the patch singles out no pose of the plane.
  const std::string reg = std::string(VFREG_CLI) + " register --mode rigid --strict --fixed " +
                          p("patch.ply") + " --moving " + p("plane.stl") + " --out " +
                          p("plane_moved.ply") + " --report " + p("plane_register.json");
  const std::string reg_out = vfreg::testing::run_command(reg, &code);
  EXPECT_EQ(code, 7) << reg_out;
  EXPECT_NE(reg_out.find("\n  fit check: suspect ("), std::string::npos) << reg_out;
  EXPECT_TRUE(fs::exists(p("plane_moved.ply")));
  EXPECT_EQ(read_json(dir_ / "plane_register.json")["fit_check"]["verdict"], "suspect");
}

TEST_F(Cli, GlobalOptionsGoBeforeOrAfterTheSubcommand) {
  const std::string args =
      "eval curve --curve " + p("curve_model.csv") + " --truth " + p("curve_truth.csv");
  EXPECT_EQ(vfreg("--quiet " + args), 0);
  EXPECT_EQ(vfreg(args + " --quiet --json"), 0);
}

TEST_F(Cli, ExitCodesNameTheFault) {
  EXPECT_EQ(vfreg("register --fixed " + p("exploration.ply")), 2);               // missing options
  EXPECT_EQ(vfreg("register --fixed a --moving b --out c --mode sideways"), 2);  // bad value
  EXPECT_EQ(vfreg("register --fixed /nonexistent.ply --moving " + p("model_points.ply") +
                  " --out " + p("x.ply")),
            3);
  std::ofstream(p("broken.ply")) << "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\n";
  EXPECT_EQ(vfreg("register --fixed " + p("broken.ply") + " --moving " + p("model_points.ply") +
                  " --out " + p("x.ply")),
            3);
  std::ofstream(p("nan.xyz")) << "1 2 3\nnan 0 0\n";
  EXPECT_EQ(vfreg("eval curve --curve " + p("nan.xyz") + " --truth " + p("curve_truth.csv")), 3);
  // Nothing listens on port 1: unreachable, after the client's retries.
  EXPECT_EQ(vfreg("--server 127.0.0.1:1 model list"), 5);
  EXPECT_EQ(vfreg("--server 127.0.0.1:1 health"), 5);
  EXPECT_EQ(vfreg("health"), 2);  // needs --server
  EXPECT_EQ(vfreg("--server 127.0.0.1:1 --local model list"), 2);
  // Several replicas, none up: unreachable; a list with a host name: a usage error.
  EXPECT_EQ(vfreg("--server 127.0.0.1:1,127.0.0.1:2 model list"), 5);
  EXPECT_EQ(vfreg("--server localhost:1,127.0.0.1:2 model list"), 2);
  EXPECT_EQ(vfreg("--help"), 0);
  EXPECT_EQ(vfreg("frobnicate"), 2);
}

TEST_F(Cli, ADirectoryWhereAFileBelongsIsNamed) {
  fs::create_directories(dir_ / "some_dir.xyz");
  const std::string err = p("dir_err.txt");
  const int code = std::system((std::string(VFREG_CLI) + " register --fixed " + p("some_dir.xyz") +
                                " --moving " + p("model_points.ply") + " --out " + p("x.ply") +
                                " > /dev/null 2> " + err)
                                   .c_str());
  EXPECT_EQ(WEXITSTATUS(code), 3);
  const std::string msg = vfreg::testing::read_text(err);
  EXPECT_NE(msg.find("some_dir.xyz"), std::string::npos) << msg;
  EXPECT_NE(msg.find("is a directory"), std::string::npos) << msg;
}

// --family F --member-seed N: the member of that seed (its place in the family from the hundred's
// first seed, 1001 here), under the single phantom's file names; the half from the seed's parity.
TEST_F(Cli, PhantomWritesAFamilyMember) {
  using vfreg::phantom::FamilyKind;
  for (const auto& [family, seed, kind] :
       {std::tuple{"dome", 1001, FamilyKind::dome}, std::tuple{"lobes", 1004, FamilyKind::lobes}}) {
    const fs::path d = dir_ / ("member_" + std::string(family) + std::to_string(seed));
    ASSERT_EQ(vfreg("phantom --family " + std::string(family) + " --member-seed " +
                    std::to_string(seed) + " --out-dir " + d.string()),
              0);
    for (const char* f :
         {"model.stl", "model_points.ply", "curve_model.csv", "laser_scan.ply",
          "curve_digitized.mrk.json", "exploration.ply", "curve_truth.csv",
          "model_points_truth.ply", "phantom.json", "tissue.stl", "laser_scan_deformed.csv"})
      EXPECT_TRUE(fs::exists(d / f)) << d / f;
    EXPECT_FALSE(fs::exists(d / "curve_truth_digitized.csv"));  // a member has no digitized truth
    const nlohmann::json member = read_json(d / "phantom.json")["member"];
    const vfreg::phantom::MemberSpec spec =
        vfreg::phantom::family_specs(6, 1001, kind)[static_cast<std::size_t>(seed - 1001)];
    EXPECT_EQ(member["family"], family);
    EXPECT_EQ(member["seed"], seed);
    EXPECT_EQ(member["half"], seed % 2 == 1 ? "held_out" : "tuning");
    EXPECT_EQ(member["deformed"], spec.deformed());
    EXPECT_EQ(member["describe"], spec.describe());  // the spec within the larger family
    // The true curve lies on the moved tissue, the model's mesh moved (1 mm cells' chords).
    const vfreg::geometry::TriangleMesh model =
        vfreg::geometry::read_mesh((d / "model.stl").string());
    const vfreg::geometry::TriangleMesh tissue_mesh =
        vfreg::geometry::read_mesh((d / "tissue.stl").string());
    EXPECT_EQ(tissue_mesh.face_count(), model.face_count());
    const vfreg::geometry::MeshClosestPoint tissue(tissue_mesh);
    const vfreg::geometry::Points truth =
        vfreg::geometry::read_curve((d / "curve_truth.csv").string());
    ASSERT_GT(truth.rows(), 100);
    double worst = 0.0;
    for (Eigen::Index i = 0; i < truth.rows(); ++i)
      worst = std::max(worst, tissue.closest(truth.row(i).transpose()).distance);
    EXPECT_LT(worst, 0.1) << family << " " << seed;
    // The exploration is the member's: on the tissue but for its outliers and noise.
    const vfreg::geometry::PointSet scan =
        vfreg::geometry::read_point_set((d / "exploration.ply").string());
    EXPECT_EQ(scan.size(), read_json(d / "phantom.json")["exploration_points"].get<Eigen::Index>());
  }
  // The same seed with another first seed is another member (its categories follow its index).
  const fs::path a = dir_ / "member_first";
  ASSERT_EQ(
      vfreg("phantom --family dome --member-seed 1003 --family-first 1002 --out-dir " + a.string()),
      0);
  EXPECT_EQ(read_json(a / "phantom.json")["member"]["describe"],
            vfreg::phantom::family_specs(2, 1002)[1].describe());
}

TEST_F(Cli, PhantomFamilyMisuseIsAUsageError) {
  const std::string out = " --out-dir " + p("member_bad");
  for (const auto& [args, says] :
       {std::pair{"--family dome", "--member-seed"},                    // no seed
        std::pair{"--member-seed 3", "--family"},                       // no family
        std::pair{"--family cube --member-seed 3", "cube"},             // unknown family
        std::pair{"--family dome --member-seed 0", "--member-seed"},    // seeds start at 1
        std::pair{"--family dome --member-seed 3 --bend 2", "--bend"},  // the single phantom's
        std::pair{"--family lobes --member-seed 3 --seed 3", "--seed"},
        std::pair{"--family dome --member-seed 3 --family-first 5", "--family-first"}}) {
    std::string cmd = VFREG_CLI;
    cmd.append(" phantom ").append(args).append(out);
    int code = 0;
    const std::string said = vfreg::testing::run_command(cmd, &code);
    EXPECT_EQ(code, 2) << args << ": " << said;
    EXPECT_NE(said.find(says), std::string::npos) << args << ": " << said;
  }
  EXPECT_FALSE(fs::exists(p("member_bad")));
}

}  // namespace
