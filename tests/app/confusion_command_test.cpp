// graspscope confusion against scikit-learn (Debian's python3-sklearn) on the same data: the
// matrix and its normalisations, accuracy, per-class precision/recall/F1/support, both weighted
// kappas, MAE, off-by-one, and the calibration table recomputed in numpy; inputs as ids,
// probabilities and logits; the figures redrawn from metrics.json as drawn; bad inputs.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace graspscope {
namespace {

namespace fs = std::filesystem;
using testing::quoted;
using testing::run_graspscope;

class ConfusionCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto r = testing::run_python(R"(
import sys, numpy as np
d = sys.argv[1]
rng = np.random.default_rng(11)
n, k = 1500, 6
truth = rng.choice(k, size=n, p=[0.4, 0.2, 0.15, 0.12, 0.13, 0.0])  # class 5 never true
logits = rng.normal(size=(n, k)); logits[np.arange(n), truth] += 1.5
p = np.exp(logits) / np.exp(logits).sum(axis=1, keepdims=True)
np.save(d + "/truth.npy", truth.astype(np.int64))
np.save(d + "/logits.npy", logits.astype(np.float32))
np.save(d + "/probs.npy", p)
np.savetxt(d + "/pred.csv", logits.argmax(axis=1), fmt="%d", header="class", comments="")
)",
                                       quoted(dir_.path()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  nlohmann::json confusion(const std::string& arguments) {
    const auto r = run_graspscope("confusion " + arguments + " --json");
    EXPECT_EQ(r.exit_code, 0) << arguments << "\n" << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  }
  testing::ScratchDir dir_;
};

TEST_F(ConfusionCommand, EveryNumberEqualsScikitLearn) {
  const auto j =
      confusion("--truth " + quoted(dir_ / "truth.npy") + " --pred " + quoted(dir_ / "logits.npy"));
  ASSERT_FALSE(j.is_null());
  testing::write_text(dir_ / "metrics.json", j.dump());
  const auto check = testing::run_python(R"(
import sys, json, numpy as np
from sklearn.metrics import (confusion_matrix, accuracy_score, precision_recall_fscore_support,
                             cohen_kappa_score)
d = sys.argv[1]
m = json.load(open(d + "/metrics.json"))
t = np.load(d + "/truth.npy"); logits = np.load(d + "/logits.npy").astype(np.float64)
p = logits.argmax(axis=1); labels = list(range(6))
assert m["matrix"] == confusion_matrix(t, p, labels=labels).tolist()
with np.errstate(all="ignore"):
    for key, norm in (("row_normalised", "true"), ("column_normalised", "pred")):
        assert np.allclose(m[key], confusion_matrix(t, p, labels=labels, normalize=norm), atol=1e-12), key
assert abs(m["accuracy"] - accuracy_score(t, p)) < 1e-12
pr, rc, f1, sup = precision_recall_fscore_support(t, p, labels=labels, zero_division=0)
for c in labels:
    s = m["per_class"][c]
    assert abs(s["precision"] - pr[c]) < 1e-12 and abs(s["recall"] - rc[c]) < 1e-12
    assert abs(s["f1"] - f1[c]) < 1e-12 and s["support"] == sup[c]
assert abs(m["qwk"] - cohen_kappa_score(t, p, labels=labels, weights="quadratic")) < 1e-12
assert abs(m["kappa_linear"] - cohen_kappa_score(t, p, labels=labels, weights="linear")) < 1e-12
assert abs(m["mae"] - np.abs(t - p).mean()) < 1e-12
assert abs(m["off_by_one"] - (np.abs(t - p) <= 1).mean()) < 1e-12
assert m["difference_counts"] == np.bincount(p - t + 5, minlength=11).tolist()
prob = np.exp(logits - logits.max(axis=1, keepdims=True)); prob /= prob.sum(axis=1, keepdims=True)
e = prob @ np.linspace(0, 1, 6); b = np.minimum((e * 10).astype(int), 9)
z = np.linspace(0, 1, 6)[t]
err = 0
for i, row in enumerate(m["calibration"]["bins"]):
    sel = b == i
    assert row["count"] == sel.sum()
    if sel.any():
        assert abs(row["mean_expected"] - e[sel].mean()) < 1e-6
        assert abs(row["mean_true_value"] - z[sel].mean()) < 1e-12
        err += sel.sum() * abs(e[sel].mean() - z[sel].mean()) / len(t)
assert abs(m["calibration"]["error"] - err) < 1e-6
print("ok")
)",
                                         quoted(dir_.path()));
  EXPECT_EQ(check.out, "ok\n") << check.err;
}

TEST_F(ConfusionCommand, IdsProbabilitiesAndLogitsAgree) {
  const auto logits =
      confusion("--truth " + quoted(dir_ / "truth.npy") + " --pred " + quoted(dir_ / "logits.npy"));
  const auto probs =
      confusion("--truth " + quoted(dir_ / "truth.npy") + " --pred " + quoted(dir_ / "probs.npy"));
  const auto ids =
      confusion("--truth " + quoted(dir_ / "truth.npy") + " --pred " + quoted(dir_ / "pred.csv"));
  EXPECT_EQ(logits["matrix"], probs["matrix"]);
  EXPECT_EQ(logits["matrix"], ids["matrix"]);
  EXPECT_FALSE(ids.contains("calibration"));
  EXPECT_NEAR(logits["calibration"]["error"].get<double>(),
              probs["calibration"]["error"].get<double>(), 1e-6);
  const auto r = run_graspscope("confusion --truth " + quoted(dir_ / "truth.npy") + " --pred " +
                                quoted(dir_ / "logits.npy") + " --out " + quoted(dir_ / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "out/metrics.json"));
  EXPECT_NE(r.out.find("QWK"), std::string::npos) << r.out;
}

TEST_F(ConfusionCommand, TwoModelsFiguresAndCellMontages) {
  // A dataset of 1500 datapoints in two shards whose images encode their index.
  const auto made = testing::run_python(R"(
import sys, os, numpy as np
d = sys.argv[1]
os.makedirs(d + "/ds/tensors")
for s, rows in enumerate((1000, 500)):
    ids = np.arange(rows) + 1000 * s
    images = np.broadcast_to((ids / 1500.0).reshape(-1, 1, 1, 1), (rows, 32, 32, 1))
    np.savez_compressed(d + "/ds/tensors/depth_ims_tf_table_%05d.npz" % s, images.astype(np.float32))
np.save(d + "/ids.npy", np.arange(1500)[::-1].copy())
)",
                                        quoted(dir_.path()));
  ASSERT_EQ(made.exit_code, 0) << made.err;
  for (const char* format : {"png", "svg", "pdf"}) {
    const fs::path out = dir_ / (std::string("out_") + format);
    const auto r =
        run_graspscope("confusion --truth " + quoted(dir_ / "truth.npy") + " --pred " +
                       quoted(dir_ / "logits.npy") + " --pred2 " + quoted(dir_ / "pred.csv") +
                       " --names GUDNT,GUANT --ids " + quoted(dir_ / "ids.npy") + " --dataset " +
                       quoted(dir_ / "ds") + " --format " + format + " --out " + quoted(out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const std::string f : {"metrics.json", "report.html", "manifest.json"})
      EXPECT_TRUE(fs::exists(out / f)) << f;
    EXPECT_TRUE(fs::exists(out / (std::string("confusion.") + format)));
    EXPECT_TRUE(fs::exists(out / (std::string("differences.") + format)));
    EXPECT_TRUE(fs::exists(out / "cells/true_0_pred_0.png"));
  }
  const auto j = nlohmann::json::parse(testing::read_text(dir_ / "out_png/metrics.json"));
  ASSERT_EQ(j["models"].size(), 2u);
  EXPECT_EQ(j["models"][1]["name"], "GUANT");
  EXPECT_EQ(j["models"][0]["matrix"], j["models"][1]["matrix"]);  // the same argmax
  // report.html is the viewer with every cell embedded: its samples as metrics.json counts them,
  // and the first model's cell montages inline.
  const auto report = testing::run_python(R"(
import sys, json, re
page = open(sys.argv[1] + "/report.html").read()
data = json.loads(re.search(r'<script type="application/json" id="graspscope-data">(.*?)</script>', page, re.S).group(1))
run = "runs/0000000000000000"
metrics = json.load(open(sys.argv[1] + "/metrics.json"))
for m, model in enumerate(metrics["models"]):
    k = len(model["matrix"])
    for t in range(k):
        for p in range(k):
            cell = data["answers"][f"{run}/cell?model={m}&truth={t}&pred={p}&per_page=60"]
            assert cell["total"] == model["matrix"][t][p], (m, t, p)
            assert all(s["truth"] == t and s["pred"] == p for s in cell["items"])
assert data["answers"][f"{run}/cell?model=0&truth=0&pred=0&per_page=60"]["montage"].startswith("data:image/png;base64,")
assert [f["file"] for f in data["answers"][f"{run}/confusion"]["figures"]] == ["confusion.png", "differences.png"]
print("ok")
)",
                                          quoted(dir_ / "out_png"));
  EXPECT_EQ(report.out, "ok\n") << report.err;
  // `graspscope figure` redraws both figures from metrics.json (or its folder) with the same
  // style to the same bytes, in every format.
  for (const char* format : {"png", "svg", "pdf"})
    for (const std::string kind : {"confusion", "differences"}) {
      const fs::path drawn = dir_ / (std::string("out_") + format) / (kind + "." + format);
      const fs::path again = dir_ / ("again_" + kind + "." + format);
      const std::string in = kind == "confusion" ? "/metrics.json" : "";
      const auto r = run_graspscope("figure " + kind + " --in " +
                                    quoted(dir_ / (std::string("out_") + format + in)) +
                                    " --dpi 100 --out " + quoted(again));
      ASSERT_EQ(r.exit_code, 0) << r.err;
      EXPECT_TRUE(testing::read_text(again) == testing::read_text(drawn)) << kind << " " << format;
    }
  // The vector outputs render back.
  EXPECT_EQ(testing::run_command("rsvg-convert -o " + quoted(dir_ / "back.png") + " " +
                                 quoted(dir_ / "out_svg/confusion.svg"))
                .exit_code,
            0);
  EXPECT_EQ(testing::run_command("pdftoppm -png -r 30 " + quoted(dir_ / "out_pdf/confusion.pdf") +
                                 " " + quoted(dir_ / "back"))
                .exit_code,
            0);
  // A missing dataset is an error before anything is written.
  const auto far =
      run_graspscope("confusion --truth " + quoted(dir_ / "truth.npy") + " --pred " +
                     quoted(dir_ / "logits.npy") + " --ids " + quoted(dir_ / "ids.npy") +
                     " --dataset " + quoted(dir_ / "nothing") + " --out " + quoted(dir_ / "never"));
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "never"));
}

TEST_F(ConfusionCommand, BadInputsNameTheFile) {
  testing::write_text(dir_ / "bad.csv", "class\n0\n7\n");
  testing::write_text(dir_ / "two.csv", "class\n0\n1\n");
  const auto range = run_graspscope("confusion --truth " + quoted(dir_ / "bad.csv") + " --pred " +
                                    quoted(dir_ / "two.csv"));
  EXPECT_EQ(range.exit_code, 2);
  EXPECT_NE(range.err.find((dir_ / "bad.csv").string()), std::string::npos) << range.err;
  EXPECT_NE(range.err.find("not a class id in 0..5"), std::string::npos) << range.err;
  const auto length = run_graspscope("confusion --truth " + quoted(dir_ / "truth.npy") +
                                     " --pred " + quoted(dir_ / "two.csv"));
  EXPECT_EQ(length.exit_code, 2);
  EXPECT_NE(length.err.find("has 2 samples"), std::string::npos) << length.err;
  testing::write_text(dir_ / "nan.csv", "a,b\n0.1,nan\n0.2,0.3\n");
  testing::write_text(dir_ / "t2.csv", "t\n0\n1\n");
  const auto nan = run_graspscope("confusion --truth " + quoted(dir_ / "t2.csv") + " --pred " +
                                  quoted(dir_ / "nan.csv"));
  EXPECT_EQ(nan.exit_code, 2);
  EXPECT_NE(nan.err.find("nan.csv"), std::string::npos) << nan.err;
}

}  // namespace
}  // namespace graspscope
