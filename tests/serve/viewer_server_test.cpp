// The viewer's API against a server on an ephemeral loopback port: what it indexes and answers,
// checked against the files it reads, and every kind of bad request answered with a 4xx while it
// goes on serving.
#include "graspscope/serve/viewer_server.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <thread>

#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/core/npz.hpp"
#include "http_library.hpp"
#include "test_support.hpp"

namespace graspscope {
namespace {

namespace fs = std::filesystem;
using testing::quoted;

constexpr char kToken[] = "0123456789abcdef0123456789abcdef";
constexpr int kShards = 3, kRows = 200;

// A folder to serve: the demo session, a Dex-Net dataset of known values, and a file beside it
// that nothing may serve.
class ServedFolder {
 public:
  ServedFolder() {
    const auto demo = testing::run_graspscope("demo --out " + quoted(dir / "runs/demo"));
    EXPECT_EQ(demo.exit_code, 0) << demo.err;
    fs::create_directories(dir / "runs/dataset/tensors");
    std::mt19937 random(5);
    std::uniform_real_distribution<float> uniform(0.0f, 0.01f);
    for (int s = 0; s < kShards; ++s) {
      std::vector<float> metric(kRows), images(kRows * 32 * 32, 0.7f);
      std::vector<std::uint32_t> free(kRows);
      for (int i = 0; i < kRows; ++i) {
        free[i] = (i % 5) != 0;
        metric[i] = free[i] ? uniform(random) : 0.0f;
        images[i * 32 * 32] = static_cast<float>(s * kRows + i);  // the datapoint's index
      }
      metrics.insert(metrics.end(), metric.begin(), metric.end());
      collision_free.insert(collision_free.end(), free.begin(), free.end());
      const std::string n = std::to_string(s);
      const auto shard = [&](const std::string& field) {
        return dir / ("runs/dataset/tensors/" + field + "_0000" + n + ".npz");
      };
      write_npz(shard("robust_ferrari_canny"),
                {{"arr_0", make_npy(NpyType::kFloat32, {kRows}, metric.data())}});
      write_npz(shard("collision_free"),
                {{"arr_0", make_npy(NpyType::kUint32, {kRows}, free.data())}});
      write_npz(shard("depth_ims_tf_table"),
                {{"arr_0", make_npy(NpyType::kFloat32, {kRows, 32, 32, 1}, images.data())}});
    }
    testing::write_text(dir / "secret.txt", "not for the viewer");
  }
  testing::ScratchDir dir;
  std::vector<float> metrics;
  std::vector<std::uint32_t> collision_free;
};

class ViewerServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new ServedFolder;
    serve::ServeOptions options;
    options.roots = {folder_->dir / "runs"};
    options.port = 0;
    options.token = kToken;
    options.store = folder_->dir / "labels.sqlite";
    options.user = "tester";
    server_ = new serve::ViewerServer(options);
    port_ = server_->bind();
    thread_ = new std::thread([] { server_->serve(); });
  }
  static void TearDownTestSuite() {
    server_->stop();
    thread_->join();
    delete thread_;
    delete server_;
    delete folder_;
  }

  static httplib::Client client() {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(10, 0);
    c.set_default_headers({{"X-Graspscope-Token", kToken}});
    return c;
  }
  static nlohmann::json get_json(const std::string& path, int status = 200) {
    auto c = client();
    const auto r = c.Get(path.c_str());
    EXPECT_TRUE(r) << path;
    if (!r) return nullptr;
    EXPECT_EQ(r->status, status) << path << ": " << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json; charset=utf-8") << path;
    return nlohmann::json::parse(r->body);
  }
  static std::string id_of(const std::string& kind) {
    const nlohmann::json runs = get_json("/api/runs");
    for (const auto& run : runs.at("runs"))
      if (run.at("kind") == kind) return run.at("id");
    ADD_FAILURE() << "no " << kind << " in " << runs.dump();
    return "";
  }

  static ServedFolder* folder_;
  static serve::ViewerServer* server_;
  static std::thread* thread_;
  static int port_;
};

ServedFolder* ViewerServerTest::folder_ = nullptr;
serve::ViewerServer* ViewerServerTest::server_ = nullptr;
std::thread* ViewerServerTest::thread_ = nullptr;
int ViewerServerTest::port_ = 0;

TEST_F(ViewerServerTest, IndexesTheSessionAndTheDatasetUnderItsRoot) {
  const nlohmann::json runs = get_json("/api/runs").at("runs");
  ASSERT_EQ(runs.size(), 2u) << runs.dump();
  const nlohmann::json results = read_json_file(folder_->dir / "runs/demo/results.json");
  for (const auto& run : runs) {
    if (run.at("kind") == "session") {
      EXPECT_EQ(run.at("name"), "runs/demo");
      EXPECT_DOUBLE_EQ(run.at("summary").at("best_E"), results.at("best").at("expected"));
      EXPECT_EQ(run.at("summary").at("seed"), results.at("seed"));
    } else {
      EXPECT_EQ(run.at("kind"), "dataset");
      EXPECT_EQ(run.at("summary").at("shards"), kShards);
    }
  }
}

TEST_F(ViewerServerTest, AFolderThatAppearsShowsUpOnReload) {
  const std::size_t before = get_json("/api/runs").at("runs").size();
  const auto made =
      testing::run_graspscope("render " + quoted(testing::source_dir() / "assets/meshes/box.obj") +
                              " --formats npy --out " + quoted(folder_->dir / "runs/later/box"));
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const nlohmann::json runs = get_json("/api/runs").at("runs");
  EXPECT_EQ(runs.size(), before + 1);
  EXPECT_TRUE(std::any_of(runs.begin(), runs.end(), [](const auto& r) {
    return r.at("kind") == "render" && r.at("name") == "runs/later/box";
  }));
  fs::remove_all(folder_->dir / "runs/later");
  EXPECT_EQ(get_json("/api/runs").at("runs").size(), before);
}

// A batch folder is one run of kind batch, its items' state counted from its summary.json, and
// each of its items is a session of its own.
TEST_F(ViewerServerTest, ABatchFolderIsIndexedWithItsItems) {
  const std::size_t before = get_json("/api/runs").at("runs").size();
  const fs::path batch = folder_->dir / "batch.yaml";
  testing::write_text(
      batch,
      "session:\n  scene:\n    camera: {image_width: 160, image_height: 120, fx: 131.25, "
      "fy: 131.25, cx: 79.5, cy: 59.5, height: 0.5}\n  sampler: "
      "{min_distance_from_border: 10}\n  cem: {seeds: 10, samples: 5, iterations: 1}\n"
      "  grasp_function: {enabled: false}\nobjects:\n  - mesh: " +
          (testing::source_dir() / "assets/meshes/box.obj").string() + "\nseeds: [0, 1]\n");
  const auto made = testing::run_graspscope("batch " + quoted(batch) + " --out " +
                                            quoted(folder_->dir / "runs/later_batch"));
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const nlohmann::json runs = get_json("/api/runs").at("runs");
  EXPECT_EQ(runs.size(), before + 3);  // the batch and its two items
  const auto found =
      std::find_if(runs.begin(), runs.end(), [](const auto& r) { return r.at("kind") == "batch"; });
  ASSERT_NE(found, runs.end()) << runs.dump();
  EXPECT_EQ(found->at("name"), "runs/later_batch");
  EXPECT_EQ(found->at("summary").at("items"), 2);
  EXPECT_EQ(found->at("summary").at("done"), 2);
  EXPECT_EQ(found->at("summary").at("failed"), 0);
  const std::size_t items = std::count_if(runs.begin(), runs.end(), [](const auto& r) {
    return r.at("kind") == "session" &&
           r.at("name").template get<std::string>().rfind("runs/later_batch/items/", 0) == 0;
  });
  EXPECT_EQ(items, 2u);
  fs::remove_all(folder_->dir / "runs/later_batch");
  EXPECT_EQ(get_json("/api/runs").at("runs").size(), before);
}

TEST_F(ViewerServerTest, SessionViewHoldsEveryIterationAndTheImages) {
  const std::string id = id_of("session");
  const nlohmann::json view = get_json("/api/runs/" + id + "/session");
  const nlohmann::json results = read_json_file(folder_->dir / "runs/demo/results.json");
  ASSERT_EQ(view.at("runs").size(), 2u);  // the demo compares two scorers
  const auto& iterations = view.at("runs").at(0).at("iterations");
  ASSERT_EQ(iterations.size(), results.at("iterations").size());
  for (std::size_t i = 0; i < iterations.size(); ++i) {
    const auto& saved = results.at("iterations").at(i).at("candidates");
    const auto& shown = iterations.at(i).at("candidates");
    ASSERT_EQ(shown.size(), saved.size());
    for (std::size_t c = 0; c < shown.size(); ++c) {
      EXPECT_EQ(shown.at(c).at("id"), saved.at(c).at("id"));
      EXPECT_DOUBLE_EQ(shown.at(c).at("E"), saved.at(c).at("expected"));
      EXPECT_DOUBLE_EQ(shown.at(c).at("x"), saved.at(c).at("grasp").at("center").at(0));
    }
  }
  EXPECT_EQ(view.at("runs").at(0).at("best").at("id"), results.at("best").at("id"));
  EXPECT_EQ(view.at("colormap").at("table").size(), 256u);

  auto c = client();
  const auto depth = c.Get(("/api/runs/" + id + "/depth.png").c_str());
  ASSERT_TRUE(depth);
  ASSERT_EQ(depth->status, 200);
  const cv::Mat image = cv::imdecode(
      std::vector<unsigned char>(depth->body.begin(), depth->body.end()), cv::IMREAD_COLOR);
  EXPECT_EQ(image.cols, 640);
  EXPECT_EQ(image.rows, 480);
  const std::string best = std::to_string(results.at("best").at("id").get<int>());
  const auto crop =
      c.Get(("/api/runs/" + id + "/crop.png?iteration=" +
             std::to_string(results.at("best").at("iteration").get<int>()) + "&grasp=" + best)
                .c_str());
  ASSERT_TRUE(crop);
  EXPECT_EQ(crop->status, 200);
  EXPECT_EQ(cv::imdecode(std::vector<unsigned char>(crop->body.begin(), crop->body.end()),
                         cv::IMREAD_COLOR)
                .cols,
            32);
  const auto file = c.Get(("/api/runs/" + id + "/files/results.json").c_str());
  ASSERT_TRUE(file);
  EXPECT_EQ(file->body, testing::read_text(folder_->dir / "runs/demo/results.json"));
}

TEST_F(ViewerServerTest, BinsAndFiltersMatchTheData) {
  const std::string id = id_of("dataset");
  const nlohmann::json bins =
      get_json("/api/runs/" + id + "/bins?method=threshold&threshold=0.005");
  const std::size_t n = folder_->metrics.size();
  EXPECT_EQ(bins.at("datapoints"), n);
  std::size_t collided = 0, above = 0;
  for (std::size_t i = 0; i < n; ++i) {
    collided += folder_->collision_free[i] == 0;
    above += folder_->collision_free[i] != 0 && folder_->metrics[i] > 0.005f;
  }
  // The threshold method as gqcnn trains: class 1 the collision-free values > T, 0 the rest.
  EXPECT_EQ(bins.at("binning").at("counts").at(0), n - above);
  EXPECT_EQ(bins.at("binning").at("counts").at(1), above);
  const nlohmann::json jenks = get_json("/api/runs/" + id + "/bins?method=jenks&classes=4");
  EXPECT_EQ(jenks.at("binning").at("counts").at(0), collided);  // class 0: the collisions
  EXPECT_EQ(jenks.at("binning").at("edges").size(), 2u);
  const nlohmann::json page =
      get_json("/api/runs/" + id +
               "/datapoints?method=threshold&threshold=0.005&class=-1&per_page=500&filter=" +
               httplib::detail::encode_query_param(
                   "robust_ferrari_canny > 0.005 and not (collision_free == 0)"));
  EXPECT_EQ(page.at("total"), above);
  for (const auto& item : page.at("items")) {
    const std::size_t i = item.at("index");
    EXPECT_GT(folder_->metrics[i], 0.005f);
    EXPECT_EQ(item.at("shard").get<int>() * kRows + item.at("row").get<int>(), static_cast<int>(i));
  }
  // A datapoint's image is its own: the test wrote its index into the first pixel.
  auto c = client();
  const auto png =
      c.Get(("/api/runs/" + id + "/datapoint.png?index=" + std::to_string(2 * kRows + 7)).c_str());
  ASSERT_TRUE(png);
  EXPECT_EQ(png->status, 200);
  EXPECT_EQ(
      get_json("/api/runs/" + id + "/datapoint.png?index=" + std::to_string(kShards * kRows), 404)
          .at("error")
          .get<std::string>()
          .find("datapoint"),
      0u);
}

TEST_F(ViewerServerTest, BadRequestsGetA4xxAndTheServerGoesOn) {
  const std::string session = id_of("session"), dataset = id_of("dataset");
  struct Case {
    std::string path;
    int status;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"/api/runs/" + session + "/files/%2e%2e/%2e%2e/secret.txt", 403, "not a path inside"},
      {"/api/runs/" + session + "/files/..%2F..%2Fsecret.txt", 403, "not a path inside"},
      {"/api/runs/" + session + "/files/%2Fetc%2Fpasswd", 403, "not a path inside"},
      {"/api/runs/" + session + "/files/not_listed.json", 404, "not listed"},
      {"/api/runs/ffffffffffffffff", 404, "not in the index"},
      {"/api/runs/" + dataset + "/session", 404, "not a session"},
      {"/api/runs/" + dataset + "/bins?classes=abc", 400, "parameter 'classes'"},
      {"/api/runs/" + dataset + "/bins?classes=1000", 400, "parameter 'classes'"},
      {"/api/runs/" + dataset + "/bins?method=magic", 400, "method"},
      {"/api/runs/" + dataset + "/bins?metric=no_such_field", 404, "no field"},
      {"/api/runs/" + dataset + "/bins?metric=depth_ims_tf_table", 400, "more than one value"},
      {"/api/runs/" + dataset +
           "/datapoints?filter=" + httplib::detail::encode_query_param("robust_ferrari_canny >> 1"),
       400, "filter"},
      {"/api/runs/" + dataset + "/datapoints?per_page=100000", 400, "per_page"},
      {"/api/runs/" + session + "/crop.png?grasp=999999", 404, "grasp 999999"},
      {"/api/nothing", 404, "no such page"},
      // Bytes that are not UTF-8, quoted in the answer's JSON as U+FFFD.
      {"/api/r%CE%CEuns", 404, "no such page or API route: /api/r\xEF\xBF\xBD\xEF\xBF\xBDuns"},
      {"/api/runs/%CE%CE/session", 404, "no such page"},
      {"/api/runs/" + session + "/files/%CE%FF.json", 404, "not listed"},
  };
  for (const Case& c : cases) {
    const nlohmann::json answer = get_json(c.path, c.status);
    EXPECT_NE(answer.at("error").get<std::string>().find(c.says), std::string::npos)
        << c.path << ": " << answer.dump();
  }
  // A symbolic link inside a run's folder to a file outside the roots.
  fs::rename(folder_->dir / "runs/demo/mask.png", folder_->dir / "mask.png");
  fs::create_symlink(folder_->dir / "secret.txt", folder_->dir / "runs/demo/mask.png");
  EXPECT_NE(get_json("/api/runs/" + session + "/files/mask.png", 403)
                .at("error")
                .get<std::string>()
                .find("link out"),
            std::string::npos);
  fs::remove(folder_->dir / "runs/demo/mask.png");
  fs::rename(folder_->dir / "mask.png", folder_->dir / "runs/demo/mask.png");

  httplib::Client c("127.0.0.1", port_);
  const auto no_token = c.Get("/api/runs");
  ASSERT_TRUE(no_token);
  EXPECT_EQ(no_token->status, 401);
  const auto wrong = c.Get("/api/runs", {{"X-Graspscope-Token", std::string(32, 'f')}});
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 403);
  const auto rebinding =
      c.Get("/api/runs", {{"X-Graspscope-Token", kToken}, {"Host", "attacker.example:8765"}});
  ASSERT_TRUE(rebinding);
  EXPECT_EQ(rebinding->status, 403);
  const auto huge = c.Post("/api/runs", {{"X-Graspscope-Token", kToken}},
                           std::string(2 * 1024 * 1024, 'x'), "application/json");
  ASSERT_TRUE(huge);
  EXPECT_EQ(huge->status, 413);
  const auto bad_json =
      c.Post("/api/runs", {{"X-Graspscope-Token", kToken}}, "{not json", "application/json");
  ASSERT_TRUE(bad_json);
  EXPECT_GE(bad_json->status, 400);
  EXPECT_LT(bad_json->status, 500);
  const auto long_uri =
      c.Get(("/api/runs?" + std::string(20000, 'a')).c_str(), {{"X-Graspscope-Token", kToken}});
  ASSERT_TRUE(long_uri);
  EXPECT_EQ(long_uri->status, 414);
  // Still serving, and the first visit's token becomes a cookie.
  const auto page = c.Get((std::string("/?token=") + kToken).c_str());
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->get_header_value("Set-Cookie").find(kToken), std::string::npos);
  const auto with_cookie =
      c.Get("/api/runs", {{"Cookie", std::string("graspscope_token=") + kToken}});
  ASSERT_TRUE(with_cookie);
  EXPECT_EQ(with_cookie->status, 200);
}

// A session folder named in bytes that are not UTF-8: listed and viewed, the name quoted with
// U+FFFD.
TEST_F(ViewerServerTest, ASessionFolderWhoseNameIsNotUtf8IsServed) {
  const fs::path plain = folder_->dir / "runs/demo", odd = folder_->dir / "runs/d\xCE\xCEmo";
  fs::rename(plain, odd);
  const std::string replaced = "d\xEF\xBF\xBD\xEF\xBF\xBDmo";
  std::string id;
  const nlohmann::json runs = get_json("/api/runs").at("runs");
  for (const auto& run : runs)
    if (run.at("kind") == "session" &&
        run.at("name").get<std::string>().find(replaced) != std::string::npos)
      id = run.at("id");
  EXPECT_FALSE(id.empty()) << runs.dump();
  if (!id.empty()) {
    EXPECT_NE(get_json("/api/runs/" + id + "/session").at("name").get<std::string>().find(replaced),
              std::string::npos);
  }
  fs::rename(odd, plain);
}

// A bounded load on loopback: 4 clients x 250 keep-alive requests, mixed routes, no error.
TEST_F(ViewerServerTest, ConcurrentClientsGetEveryAnswer) {
  const std::string session = id_of("session"), dataset = id_of("dataset");
  const std::vector<std::string> paths = {"/api/runs", "/api/runs/" + session,
                                          "/api/runs/" + dataset + "/bins?method=jenks",
                                          "/api/runs/" + dataset + "/datapoints?class=2"};
  std::atomic<int> failures = 0;
  std::vector<double> latencies[4];
  std::vector<std::thread> clients;
  for (int t = 0; t < 4; ++t)
    clients.emplace_back([&, t] {
      auto c = client();
      c.set_keep_alive(true);
      for (int i = 0; i < 250; ++i) {
        const auto start = std::chrono::steady_clock::now();
        const auto r = c.Get(paths[(i + t) % paths.size()].c_str());
        latencies[t].push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count());
        if (!r || r->status != 200) ++failures;
      }
    });
  for (auto& t : clients) t.join();
  EXPECT_EQ(failures, 0);
  std::vector<double> all;
  for (const auto& l : latencies) all.insert(all.end(), l.begin(), l.end());
  std::sort(all.begin(), all.end());
  std::printf("%zu requests: median %.2f ms, p99 %.2f ms\n", all.size(), all[all.size() / 2],
              all[all.size() * 99 / 100]);
}

TEST(ServeOptions, RefusesWhatWouldExposeOrCannotServe) {
  testing::ScratchDir dir;
  serve::ServeOptions o;
  EXPECT_THROW(o.validate(), Error);  // no root
  o.roots = {dir / "missing"};
  testing::expect_file_error([&] { o.validate(); }, dir / "missing", "not a folder");
  o.roots = {dir.path()};
  o.store = dir / "labels.sqlite";
  o.host = "192.0.2.1";               // a documentation address: refused before anything binds
  EXPECT_THROW(o.validate(), Error);  // beyond this machine with no token
  o.token = kToken;
  EXPECT_NO_THROW(o.validate());
  o.user = "no spaces allowed";
  EXPECT_THROW(o.validate(), Error);
  EXPECT_TRUE(serve::is_loopback_host("127.0.0.1"));
  EXPECT_TRUE(serve::is_loopback_host("127.1.2.3"));
  EXPECT_TRUE(serve::is_loopback_host("::1"));
  EXPECT_FALSE(serve::is_loopback_host("192.0.2.1"));
  EXPECT_FALSE(serve::is_loopback_host("10.0.0.1"));
  const std::string a = serve::make_access_token(), b = serve::make_access_token();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_NE(a, b);
}

}  // namespace
}  // namespace graspscope
