// graspscope batch: every item into its own folder, reruns that skip complete items, failures
// recorded while the rest go on, the report rebuilt from the folder alone, shards that
// partition the items, and the Slurm scripts.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>

#include "test_support.hpp"

namespace graspscope {
namespace {

namespace fs = std::filesystem;
using testing::quoted;
using testing::read_text;
using testing::ScratchDir;
using testing::write_text;

// A small camera and a short CEM, so that an item takes a fraction of a second.
const char* const kTemplate = R"(session:
  scene:
    camera: {image_width: 160, image_height: 120, fx: 131.25, fy: 131.25, cx: 79.5, cy: 59.5, height: 0.5}
  sampler: {min_distance_from_border: 10}
  cem: {seeds: 20, samples: 10, iterations: 2}
  grasp_function: {enabled: false}
)";

const char* const kScorers = R"(scorers:
  - {name: robust, kind: analytic, analytic: {samples: 5}}
  - {name: nominal, kind: analytic, analytic: {samples: 1, grasp_sigma_t: 0, grasp_sigma_r: 0, object_sigma_t: 0, object_sigma_r: 0, friction_sigma: 0}}
)";

// meshes/box.obj and meshes/cylinder.stl beside the batch file.
void copy_meshes(const ScratchDir& dir) {
  fs::create_directories(dir / "meshes");
  for (const char* mesh : {"box.obj", "cylinder.stl"})
    fs::copy_file(testing::source_dir() / "assets/meshes" / mesh, dir / "meshes" / mesh);
}

// dir/ds: a Dex-Net dataset of 40 grasps on the box, as `sample --dataset` writes it.
::testing::AssertionResult sample_dataset(const ScratchDir& dir) {
  copy_meshes(dir);
  const auto sampled = testing::run_graspscope("sample " + quoted(dir / "meshes" / "box.obj") +
                                               " --grasps 40 --out " + quoted(dir / "sampled") +
                                               " --dataset " + quoted(dir / "ds"));
  if (sampled.exit_code == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << sampled.err;
}

fs::path write_batch(const ScratchDir& dir, const std::string& objects,
                     const std::string& more = "seeds: [0]\n") {
  copy_meshes(dir);
  const fs::path file = dir / "batch.yaml";
  write_text(file, std::string(kTemplate) + objects + kScorers + more);
  return file;
}

const char* const kTwoMeshes = "objects:\n  - mesh: meshes/*\n";

testing::CommandResult batch(const fs::path& file, const fs::path& out,
                             const std::string& more = "") {
  return testing::run_graspscope("batch " + quoted(file) + " --out " + quoted(out) + " " + more);
}

nlohmann::json summary_of(const fs::path& out) {
  return nlohmann::json::parse(read_text(out / "summary.json"));
}

TEST(BatchCommand, RunsEveryItemIntoItsFolderAndReportsEachAsItsFolderSays) {
  ScratchDir dir;
  const fs::path file = write_batch(dir, kTwoMeshes, "seeds: [0, 1]\n");
  const auto run = batch(file, dir / "out", "--jobs 2");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, (dir / "out" / "index.html").string() + "\n");
  const nlohmann::json summary = summary_of(dir / "out");
  EXPECT_EQ(summary["schema"], "graspscope.batch/1");
  ASSERT_EQ(summary["items"].size(), 8u);  // 2 meshes x 2 scorers x 2 seeds
  std::set<std::string> ids, combinations;
  for (const auto& item : summary["items"]) {
    EXPECT_EQ(item["state"], "done") << item.dump();
    ids.insert(item["id"].get<std::string>());
    combinations.insert(item["object"].get<std::string>() + "/" +
                        item["scorer"].get<std::string>() + "/" + item["seed"].dump());
    // What the item's own results say.
    const auto results = nlohmann::json::parse(
        read_text(dir / "out" / item["folder"].get<std::string>() / "results.json"));
    EXPECT_EQ(item["best_expected"], results["best"]["expected"]);
    EXPECT_EQ(item["best_class"], results["best"]["class"]);
    EXPECT_EQ(item["grasps_sampled"], results["iterations"][0]["candidates"].size());
    EXPECT_EQ(item["seed"], results["seed"]);
    EXPECT_EQ(item["scorer"], results["scorer"]["name"]);
    EXPECT_EQ(item["object"], results["objects"][0]["name"]);
    ASSERT_EQ(item["elite_expected"].size(), 2u);  // the two refits
    double sum = 0;
    int elites = 0;
    for (const auto& c : results["iterations"][1]["candidates"])
      if (c["elite"].get<bool>()) sum += c["expected"].get<double>(), ++elites;
    EXPECT_NEAR(item["elite_expected"][1].get<double>(), sum / elites, 1e-12);
  }
  EXPECT_EQ(ids.size(), 8u);
  EXPECT_EQ(combinations.size(), 8u);
  EXPECT_TRUE(combinations.count("box/robust/0")) << *combinations.begin();
  EXPECT_TRUE(combinations.count("cylinder/nominal/1"));
  // summary.csv holds the same rows, as Python's csv module reads them.
  const auto csv = testing::run_python(
      R"(
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
items = json.load(open(sys.argv[2]))["items"]
assert len(rows) == len(items), (len(rows), len(items))
for row, item in zip(rows, items):
    assert row["id"] == item["id"] and row["object"] == item["object"], (row, item)
    assert abs(float(row["best_expected"]) - item["best_expected"]) < 1e-6, (row, item)
    elites = [float(e) for e in row["elite_expected"].split(";")]
    assert len(elites) == len(item["elite_expected"]), (row, item)
    assert all(abs(a - b) < 1e-5 for a, b in zip(elites, item["elite_expected"])), (row, item)
print("ok")
)",
      quoted(dir / "out" / "summary.csv") + " " + quoted(dir / "out" / "summary.json"));
  EXPECT_EQ(csv.out, "ok\n") << csv.err;
  // The page holds every row and a thumbnail of each, and names its own files in the manifest.
  const std::string page = read_text(dir / "out" / "index.html");
  for (const auto& id : ids) EXPECT_NE(page.find(id), std::string::npos) << id;
  std::size_t thumbnails = 0;
  for (std::size_t at = 0; (at = page.find("data:image/png;base64,", at)) != std::string::npos;
       ++at)
    ++thumbnails;
  EXPECT_GE(thumbnails, 8u);
  const std::string manifest = read_text(dir / "out" / "manifest.json");
  for (const char* name :
       {"index.html", "summary.csv", "summary.json", "best_expected.png", "final_grasps.png"}) {
    EXPECT_NE(manifest.find(name), std::string::npos) << name;
    EXPECT_TRUE(fs::is_regular_file(dir / "out" / name)) << name;
  }
}

TEST(BatchCommand, ARerunSkipsCompleteItemsAndRunsOnlyWhatIsMissing) {
  ScratchDir dir;
  const fs::path file = write_batch(dir, kTwoMeshes);
  ASSERT_EQ(batch(file, dir / "out", "--jobs 2").exit_code, 0);
  const nlohmann::json first = summary_of(dir / "out");
  const std::string removed = first["items"][1]["id"];
  const fs::path removed_results = dir / "out" / "items" / removed / "results.json";
  const std::string before = read_text(removed_results);
  const fs::path kept = dir / "out" / "items" / first["items"][0]["id"].get<std::string>();
  const auto kept_time = fs::last_write_time(kept / "results.json");

  const auto again = batch(file, dir / "out", "--json");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const auto j = nlohmann::json::parse(again.out);
  EXPECT_EQ(j["skipped"], 4);
  EXPECT_EQ(j["done"], 0);

  fs::remove_all(dir / "out" / "items" / removed);
  const auto third = batch(file, dir / "out", "--json");
  ASSERT_EQ(third.exit_code, 0) << third.err;
  const auto k = nlohmann::json::parse(third.out);
  EXPECT_EQ(k["skipped"], 3);
  EXPECT_EQ(k["done"], 1);
  EXPECT_TRUE(read_text(removed_results) == before);  // the same seed, the same bytes
  EXPECT_EQ(fs::last_write_time(kept / "results.json"), kept_time);
}

TEST(BatchCommand, FailingItemsAreRecordedWithTheirReasonAndTheRestGoOn) {
  ScratchDir dir;
  copy_meshes(dir);
  write_text(dir / "meshes" / "broken.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n");
  // A flat plate seen from above has no depth edges: its sampling stage fails (exit 1).
  fs::copy_file(testing::source_dir() / "assets/meshes/plate.stl", dir / "meshes" / "plate.stl");
  const fs::path file = dir / "batch.yaml";
  write_text(file, std::string(kTemplate) +
                       "objects:\n  - mesh: meshes/box.obj\n  - mesh: meshes/broken.obj\n"
                       "  - mesh: meshes/plate.stl\n"
                       "scorers:\n  - {name: robust, kind: analytic, analytic: {samples: 5}}\n");
  const auto run = batch(file, dir / "out", "--jobs 2");
  EXPECT_EQ(run.exit_code, 1) << run.err;
  std::map<std::string, nlohmann::json> by_object;
  const nlohmann::json summary = summary_of(dir / "out");
  for (const auto& item : summary["items"]) by_object[item["object"].get<std::string>()] = item;
  ASSERT_EQ(by_object.size(), 3u);
  EXPECT_EQ(by_object["box"]["state"], "done");
  EXPECT_EQ(by_object["broken"]["state"], "failed");
  EXPECT_EQ(by_object["broken"]["exit_code"], 2);
  EXPECT_NE(by_object["broken"]["failure"].get<std::string>().find("broken.obj"), std::string::npos)
      << by_object["broken"].dump();
  EXPECT_EQ(by_object["plate"]["state"], "failed");
  EXPECT_EQ(by_object["plate"]["exit_code"], 1);
  EXPECT_NE(by_object["plate"]["failure"].get<std::string>().find("no antipodal grasps"),
            std::string::npos)
      << by_object["plate"].dump();
  // A failed item leaves nothing in its folder, and its reason in failures/.
  for (const char* object : {"broken", "plate"}) {
    const std::string id = by_object[object]["id"];
    EXPECT_FALSE(fs::exists(dir / "out" / "items" / id / "manifest.json")) << object;
    const auto failure =
        nlohmann::json::parse(read_text(dir / "out" / "failures" / (id + ".json")));
    EXPECT_EQ(failure["exit_code"], by_object[object]["exit_code"]);
  }
  const std::string page = read_text(dir / "out" / "index.html");
  EXPECT_NE(page.find("no antipodal grasps"), std::string::npos);
}

TEST(BatchCommand, TheReportIsRebuiltFromTheFolderAloneWithTheSameBytes) {
  ScratchDir dir;
  const fs::path file = write_batch(dir, kTwoMeshes);
  ASSERT_EQ(batch(file, dir / "out").exit_code, 0);
  std::map<std::string, std::string> written;
  const std::vector<std::string> report_files = {"index.html", "summary.csv", "summary.json",
                                                 "best_expected.png", "final_grasps.png"};
  for (const std::string& name : report_files) written[name] = read_text(dir / "out" / name);
  // Elsewhere, without the batch file or the meshes: the folder alone.
  fs::rename(dir / "out", dir / "moved");
  fs::remove(file);
  fs::remove_all(dir / "meshes");
  for (const std::string& name : report_files) fs::remove(dir / "moved" / name);
  const auto report = testing::run_graspscope("batch report " + quoted(dir / "moved"));
  ASSERT_EQ(report.exit_code, 0) << report.err;
  EXPECT_EQ(report.out, (dir / "moved" / "index.html").string() + "\n");
  for (const auto& [name, bytes] : written)
    EXPECT_TRUE(read_text(dir / "moved" / name) == bytes) << name;
  const auto not_a_batch = testing::run_graspscope("batch report " + quoted(dir / "meshes"));
  EXPECT_EQ(not_a_batch.exit_code, 2) << not_a_batch.err;
}

TEST(BatchCommand, ABadBatchFileExitsTwoWithOneLineNamingTheLineAndWritesNothing) {
  ScratchDir dir;
  copy_meshes(dir);
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {"objects:\n  - mesh: meshes/box.obj\nscorer:\n  - {kind: analytic}\n",
       "batch.yaml:3: scorer: unknown key (did you mean 'scorers'?)"},
      {"session:\n  cem: {seedz: 3}\nobjects:\n  - mesh: meshes/box.obj\n",
       "batch.yaml:2: cem.seedz: unknown key (did you mean 'seeds'?)"},
      {"objects:\n  - mesh: meshes/*.ply\n", "batch.yaml:2: objects[0].mesh: '"},
      {"objects:\n  - mesh: meshes/box.obj\n    stable_pose: [0, x]\n",
       "batch.yaml:3: objects[0].stable_pose[1]: expected a stable-pose index"},
      {"objects:\n  - mesh: meshes/box.obj\n    rotation_dg: 3\n",
       "batch.yaml:3: scene.objects[0].rotation_dg: unknown key (did you mean 'rotation_deg'?)"},
      {"objects:\n  - mesh: meshes/box.obj\nscorers:\n  - {kind: analytc}\n",
       "batch.yaml:4: scorer.kind: 'analytc' is not one of"},
      {"objects:\n  - mesh: meshes/box.obj\nscorers:\n  - {kind: analytic}\n  - {kind: analytic}\n",
       "'analytic' names two scorers"},
      {"objects:\n  - mesh: meshes/box.obj\nseeds: [1, 1]\n",
       "batch.yaml:3: seeds[1]: given twice"},
      {"objects:\n  - mesh: meshes/box.obj\n  - mesh: meshes/box.*\n", "makes the same item as"},
      {"audits:\n  - {metric: x}\n", "batch.yaml:2: audits[0].dataset: missing"},
      {"objects:\n  - {mesh: meshes/box.obj\n", "batch.yaml:3: invalid YAML"},
  };
  for (const Case& c : cases) {
    write_text(dir / "batch.yaml", c.text);
    const auto run = batch(dir / "batch.yaml", dir / "out");
    EXPECT_EQ(run.exit_code, 2) << c.text << run.err;
    EXPECT_NE(run.err.find(c.expected), std::string::npos) << c.text << "\n" << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << c.text;
  }
}

// Audits and confusions as items: the models' metrics as the report shows them, against
// scikit-learn on the same files, and an audit's counts as its audit.json says.
TEST(BatchCommand, AuditsAndConfusionsAreItemsWithTheirMetrics) {
  ScratchDir dir;
  ASSERT_TRUE(sample_dataset(dir));
  const auto made = testing::run_python(R"(
import numpy as np, sys
rng = np.random.default_rng(5)
truth = rng.integers(0, 6, 300)
np.save(sys.argv[1] + "/truth.npy", truth)
np.save(sys.argv[1] + "/a.npy", np.clip(truth + rng.integers(-1, 2, 300), 0, 5))
np.save(sys.argv[1] + "/b.npy", rng.integers(0, 6, 300))
)",
                                        quoted(dir.path()));
  ASSERT_EQ(made.exit_code, 0) << made.err;
  write_text(dir / "batch.yaml",
             "audits:\n  - {dataset: ds, method: jenks, bootstraps: 2}\n"
             "confusions:\n  - {name: close, truth: truth.npy, pred: a.npy, classes: 6}\n"
             "  - {name: random, truth: truth.npy, pred: b.npy, classes: 6}\n");
  const auto run = batch(dir / "batch.yaml", dir / "out");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json summary = summary_of(dir / "out");
  ASSERT_EQ(summary["items"].size(), 3u);
  const auto& audit = summary["items"][0];
  EXPECT_EQ(audit["kind"], "audit");
  EXPECT_EQ(audit["datapoints"], 40);
  EXPECT_EQ(audit["damaged_shards"], 0);
  const auto audit_json = nlohmann::json::parse(
      read_text(dir / "out" / audit["folder"].get<std::string>() / "audit.json"));
  EXPECT_EQ(audit["positives"], audit_json["positives"]);
  testing::write_text(dir / "summary_items.json", summary["items"].dump());
  const auto check = testing::run_python(R"(
import json, numpy as np, sys
from sklearn.metrics import accuracy_score, cohen_kappa_score, mean_absolute_error
items = json.load(open(sys.argv[1] + "/summary_items.json"))
truth = np.load(sys.argv[1] + "/truth.npy")
for item, pred in zip(items[1:], ["a.npy", "b.npy"]):
    p = np.load(sys.argv[1] + "/" + pred)
    assert item["kind"] == "confusion" and item["samples"] == len(truth), item
    assert abs(item["accuracy"] - accuracy_score(truth, p)) < 1e-12, item
    assert abs(item["mae"] - mean_absolute_error(truth, p)) < 1e-12, item
    assert abs(item["off_by_one"] - np.mean(np.abs(truth - p) <= 1)) < 1e-12, item
    assert abs(item["qwk"] - cohen_kappa_score(truth, p, weights="quadratic")) < 1e-9, item
print("ok")
)",
                                         quoted(dir.path()));
  EXPECT_EQ(check.out, "ok\n") << check.err;
  EXPECT_EQ(summary["items"][1]["object"], "close");
  const std::string page = read_text(dir / "out" / "index.html");
  // Each model's confusion matrix is embedded beside the table.
  EXPECT_NE(page.find("\"figure\":\"data:image/png;base64,"), std::string::npos);
}

// An audit given `parts: N` runs as N items of `audit --shard I/N`, joined by `audit merge` when
// the report is written: the same audit.json as the audit in one piece.
TEST(BatchCommand, AnAuditInPartsIsJoinedIntoTheWholeAudit) {
  ScratchDir dir;
  ASSERT_TRUE(sample_dataset(dir));
  write_text(dir / "batch.yaml",
             "audits:\n  - {dataset: ds, bootstraps: 3}\n  - {dataset: ds, bootstraps: 3, "
             "parts: 3}\n");
  const auto run = batch(dir / "batch.yaml", dir / "out", "--jobs 2");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json summary = summary_of(dir / "out");
  ASSERT_EQ(summary["items"].size(), 5u);  // the whole audit, 3 parts, their merge
  const auto& whole = summary["items"][0];
  const auto& merged = summary["items"][4];
  for (int i = 1; i <= 3; ++i) EXPECT_EQ(summary["items"][i]["kind"], "audit part");
  EXPECT_EQ(merged["kind"], "audit");
  EXPECT_EQ(merged["state"], "done") << merged.dump();
  EXPECT_EQ(merged["folder"].get<std::string>().rfind("merged/", 0), 0u);
  EXPECT_EQ(merged["datapoints"], whole["datapoints"]);
  EXPECT_TRUE(read_text(dir / "out" / merged["folder"].get<std::string>() / "audit.json") ==
              read_text(dir / "out" / whole["folder"].get<std::string>() / "audit.json"));
  // A part lost after the merge: the merge stays; the part runs again on the next batch.
  fs::remove_all(dir / "out" / summary["items"][2]["folder"].get<std::string>());
  const auto report = testing::run_graspscope("batch report " + quoted(dir / "out"));
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const nlohmann::json after = summary_of(dir / "out");
  EXPECT_EQ(after["items"][2]["state"], "missing");
  EXPECT_EQ(after["items"][4]["state"], "done");
  write_text(dir / "bad.yaml", "audits:\n  - {dataset: ds, parts: 1}\n");
  const auto one_part = batch(dir / "bad.yaml", dir / "out2");
  EXPECT_EQ(one_part.exit_code, 2);
  EXPECT_NE(one_part.err.find("audits[0].parts: expected the number of parts"), std::string::npos)
      << one_part.err;
}

// The shard contract through the command: for random N, the parts list every item once.
TEST(BatchCommand, ShardsPartitionTheItems) {
  ScratchDir dir;
  const fs::path file = write_batch(dir, kTwoMeshes, "seeds: [0, 1, 2, 3, 4]\n");  // 20 items
  const auto all = batch(file, dir / "out", "--dry-run --json");
  ASSERT_EQ(all.exit_code, 0) << all.err;
  std::vector<std::string> every;
  const nlohmann::json listed = nlohmann::json::parse(all.out);
  for (const auto& item : listed["items"]) every.push_back(item["id"]);
  ASSERT_EQ(every.size(), 20u);
  std::mt19937 random(3);
  // Two random part counts, and more parts than items (some parts empty).
  for (const int n : {2 + static_cast<int>(random() % 7), 2 + static_cast<int>(random() % 7), 23}) {
    std::vector<std::string> joined;
    std::size_t smallest = 100, largest = 0;
    for (int i = 0; i < n; ++i) {
      const auto part =
          batch(file, dir / "out",
                "--dry-run --json --shard " + std::to_string(i) + "/" + std::to_string(n));
      ASSERT_EQ(part.exit_code, 0) << part.err;
      const nlohmann::json items = nlohmann::json::parse(part.out).at("items");
      smallest = std::min(smallest, items.size());
      largest = std::max(largest, items.size());
      for (const auto& item : items) joined.push_back(item["id"]);
    }
    EXPECT_EQ(joined, every) << n << " shards";
    EXPECT_LE(largest - smallest, 1u) << n << " shards";
  }
  EXPECT_EQ(batch(file, dir / "out", "--dry-run --shard 3/3").exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(BatchCommand, TheDefaultsRunAsPrinted) {
  ScratchDir dir;
  const auto defaults = testing::run_graspscope("batch --defaults");
  ASSERT_EQ(defaults.exit_code, 0) << defaults.err;
  write_text(dir / "example.yaml", defaults.out);
  const auto listed = batch(dir / "example.yaml", dir / "out", "--dry-run --json");
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  // l_shape and sphere (*.off), the mug at poses 0 and 2, the cylinder; two scorers, two seeds.
  EXPECT_EQ(nlohmann::json::parse(listed.out)["items"].size(), 20u);
}

// The shipped batch over the models lists the items its comment promises.
TEST(BatchCommand, TheShippedModelsBatchListsItsItems) {
  ScratchDir dir;
  const auto listed =
      batch(testing::source_dir() / "assets/batches/models.yaml", dir / "out", "--dry-run --json");
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  const nlohmann::json items = nlohmann::json::parse(listed.out).at("items");
  EXPECT_EQ(items.size(), 36u);  // 6 scenes (the mug in two poses) x 3 scorers x 2 seeds
  std::set<std::string> scorers;
  for (const auto& item : items) {
    const std::string text = item["item"];
    scorers.insert(text.substr(text.find(", ", text.find("pose")) + 2));
  }
  EXPECT_EQ(scorers.size(), 6u) << "3 scorers x 2 seeds";
}

TEST(BatchCommand, SlurmDryRunWritesTheArrayAndMergeScripts) {
  ScratchDir dir;
  const fs::path file = write_batch(dir, kTwoMeshes, "seeds: [0, 1, 2]\n");  // 12 items
  const auto run = batch(file, dir / "out",
                         "--slurm --dry-run --shards 5 --max-parallel 2 --partition short "
                         "--time 0:30:00 --cpus-per-task 2 --sbatch-arg=--mem=2G");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("sbatch --array=0-4%2 "), std::string::npos) << run.out;
  const std::string array = read_text(dir / "out" / "slurm" / "array.sbatch");
  for (const char* line :
       {"#SBATCH --partition=short\n", "#SBATCH --time=0:30:00\n", "#SBATCH --cpus-per-task=2\n",
        "#SBATCH --mem=2G\n", "--shard \"${SLURM_ARRAY_TASK_ID}/5\" --jobs 2 --threads 1\n"})
    EXPECT_NE(array.find(line), std::string::npos) << line << "\n" << array;
  const std::string merge = read_text(dir / "out" / "slurm" / "merge.sbatch");
  EXPECT_NE(merge.find(" batch report '" + (dir / "out").string() + "'"), std::string::npos)
      << merge;
  for (const char* script : {"array.sbatch", "merge.sbatch"}) {
    const auto syntax = testing::run_command("bash -n " + quoted(dir / "out" / "slurm" / script));
    EXPECT_EQ(syntax.exit_code, 0) << script << syntax.err;
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "items"));  // nothing ran
  const auto bad = batch(file, dir / "out", "--slurm --dry-run --sbatch-arg=mem");
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
}

}  // namespace
}  // namespace graspscope
