#include "graspscope/export/audit_part.hpp"

#include <algorithm>
#include <numeric>

#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/core/npy.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;
namespace {

constexpr const char* kSchema = "graspscope.audit-part/1";

// Everything that decides the audit's results, so that parts of other audits are told apart.
nlohmann::json options_json(const sessions::AuditOptions& o) {
  return {{"metric", o.metric},
          {"collision_field", o.collision_field},
          {"image_field", o.image_field},
          {"method", sessions::bin_method_name(o.bins.method)},
          {"classes", o.bins.classes},
          {"threshold", o.bins.threshold},
          {"clip_sigma", o.bins.clip_sigma},
          {"bootstraps", o.bootstraps},
          {"bootstrap_sample", o.bootstrap_sample},
          {"samples_per_class", o.samples_per_class},
          {"shuffle_pairs_per_shard", o.shuffle_pairs_per_shard},
          {"seed", o.seed},
          {"strict", o.strict},
          {"fields", o.fields}};
}

sessions::AuditOptions options_from(const nlohmann::json& j, const fs::path& file) {
  sessions::AuditOptions o;
  o.metric = j.at("metric").get<std::string>();
  o.collision_field = j.at("collision_field").get<std::string>();
  o.image_field = j.at("image_field").get<std::string>();
  o.bins.method = sessions::parse_bin_method(j.at("method").get<std::string>(),
                                             file.string() + ": options.method");
  o.bins.classes = j.at("classes").get<int>();
  o.bins.threshold = j.at("threshold").get<double>();
  o.bins.clip_sigma = j.at("clip_sigma").get<double>();
  o.bootstraps = j.at("bootstraps").get<int>();
  o.bootstrap_sample = j.at("bootstrap_sample").get<std::size_t>();
  o.samples_per_class = j.at("samples_per_class").get<int>();
  o.shuffle_pairs_per_shard = j.at("shuffle_pairs_per_shard").get<std::size_t>();
  o.seed = j.at("seed").get<std::uint64_t>();
  o.strict = j.at("strict").get<bool>();
  o.fields = j.at("fields").get<std::vector<std::string>>();
  o.bins.validate(file.string() + ": options");
  if (o.bootstraps < 0 || o.bootstraps > 1000 || o.samples_per_class < 0 ||
      o.samples_per_class > 64)
    throw_file_error(file,
                     "options.bootstraps must be in 0 .. 1000 and "
                     "options.samples_per_class in 0 .. 64, as audit takes them");
  return o;
}

nlohmann::json format_json(const sessions::FieldFormat& f) {
  return {{"dtype", std::string(npy_descr(f.first))}, {"shape", f.second}};
}

NpyType npy_type_of(const std::string& descr, const fs::path& file) {
  for (int t = 0; t <= static_cast<int>(NpyType::kFloat16); ++t)
    if (npy_descr(static_cast<NpyType>(t)) == descr) return static_cast<NpyType>(t);
  throw_file_error(file, "unknown dtype '" + descr + "'");
}

// The metric as read: float32 when every shard's was (the values are then exact in float32).
bool metric_is_float32(const AuditPart& part) {
  const auto& fields = part.pass.fields;
  const auto f = std::lower_bound(fields.begin(), fields.end(), part.options.metric);
  const auto& formats = part.pass.distinct[static_cast<std::size_t>(f - fields.begin())];
  return std::all_of(formats.begin(), formats.end(),
                     [](const sessions::FieldFormat& x) { return x.first == NpyType::kFloat32; });
}

std::size_t part_first(const AuditPart& p) { return p.shard.first(p.dataset_shards); }
std::size_t part_last(const AuditPart& p) { return p.shard.last(p.dataset_shards); }

fs::path part_file(const AuditPart& p) { return p.folder / "part.json"; }

// What must be the same in every part of one audit.
nlohmann::json identity(const AuditPart& p) {
  return {{"dataset", p.pass.dataset.string()},
          {"dataset_fields", p.dataset_fields},
          {"dataset_shards", p.dataset_shards},
          {"options", options_json(p.options)},
          {"fields", p.pass.fields},
          {"collision_flags", p.pass.collision_flags}};
}

// The first key in which b differs from a, with both values; "" when none.
std::string first_difference(const AuditPart& a, const AuditPart& b) {
  const nlohmann::json ja = identity(a), jb = identity(b);
  const nlohmann::json patch = nlohmann::json::diff(ja, jb);
  if (patch.empty()) return "";
  const std::string path = patch[0].at("path").get<std::string>();
  const nlohmann::json::json_pointer at(path);
  const auto value = [&](const nlohmann::json& j) {
    return j.contains(at) ? j.at(at).dump() : std::string("none");
  };
  std::string key = path.substr(1);
  std::replace(key.begin(), key.end(), '/', '.');
  return key + " is " + value(jb) + " here, " + value(ja) + " in " + part_file(a).string();
}

}  // namespace

AuditPart read_dataset_part(const sessions::TensorDatasetReader& reader,
                            const sessions::AuditOptions& options, const Shard& shard) {
  AuditPart part;
  part.pass = sessions::read_audit_pass(reader, options, shard);
  part.options = options;
  part.options.progress = false;
  part.shard = shard;
  part.dataset_shards = reader.shards().size();
  part.dataset_fields = reader.fields();
  return part;
}

void write_audit_part(const AuditPart& part, const fs::path& out, Manifest& manifest) {
  manifest.begin(out);
  const sessions::AuditPass& pass = part.pass;
  const std::size_t nf = pass.fields.size();
  nlohmann::json formats = nlohmann::json::object();
  for (std::size_t f = 0; f < nf; ++f) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& format : pass.distinct[f]) list.push_back(format_json(format));
    formats[pass.fields[f]] = list;
  }
  nlohmann::json shards = nlohmann::json::array();
  for (std::size_t s = 0; s < pass.shards.size(); ++s) {
    const sessions::PassShard& shard = pass.shards[s];
    nlohmann::json j = {
        {"number", shard.number},
        {"rows", shard.rows},
        {"formats", std::vector<std::uint32_t>(pass.formats.begin() + s * nf,
                                               pass.formats.begin() + (s + 1) * nf)},
        {"shuffle",
         {{"consecutive", shard.shuffle.consecutive},
          {"random", shard.shuffle.random},
          {"consecutive_pairs", shard.shuffle.consecutive_pairs},
          {"random_pairs", shard.shuffle.random_pairs}}}};
    if (!shard.unusual_files.empty()) {
      nlohmann::json files = nlohmann::json::object();
      for (const auto& [f, file] : shard.unusual_files) files[pass.fields[f]] = file.string();
      j["files"] = files;
    }
    shards.push_back(std::move(j));
  }
  nlohmann::json damaged = nlohmann::json::array();
  for (const auto& d : pass.damaged)
    damaged.push_back({{"shard", d.shard}, {"file", d.file.string()}, {"reason", d.reason}});
  const bool float32 = metric_is_float32(part);
  const nlohmann::json j = {
      {"schema", kSchema},
      {"dataset",
       {{"path", pass.dataset.string()},
        {"fields", part.dataset_fields},
        {"shards", part.dataset_shards}}},
      {"part",
       {{"shard", part.shard.text()}, {"first", part_first(part)}, {"last", part_last(part)}}},
      {"options", options_json(part.options)},
      {"fields", pass.fields},
      {"collision_flags", pass.collision_flags},
      {"formats", formats},
      {"shards", shards},
      {"damaged", damaged},
      {"datapoints", pass.metric.size()},
      {"metric", {{"file", "metric.npy"}, {"dtype", float32 ? "<f4" : "<f8"}}},
      {"collided", {{"file", "collided.npy"}, {"dtype", "|u1"}}}};
  const std::vector<std::size_t> shape{pass.metric.size()};
  if (float32) {
    GS_CHECK(pass.metric.is_float32(), "float32 shards give float32 values");
    write_npy(out / "metric.npy", NpyType::kFloat32, shape, pass.metric.floats().data());
  } else {
    std::vector<double> values(pass.metric.size());
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = pass.metric[i];
    write_npy(out / "metric.npy", NpyType::kFloat64, shape, values.data());
  }
  write_npy(out / "collided.npy", NpyType::kUint8, shape, pass.collided.data());
  write_json_file(out / "part.json", j);
  manifest.add("metric.npy", "the metric of every shard read whole, in shard order");
  manifest.add("collided.npy", "1 where that datapoint is a collision");
  manifest.add("part.json", "the part's shards, formats, damage, shuffle sums and options");
}

AuditPart read_audit_part(const fs::path& folder) {
  if (!fs::is_regular_file(folder / "manifest.json"))
    throw_file_error(folder, fs::is_directory(folder)
                                 ? "not a complete audit part: no manifest.json (still running, "
                                   "killed, or not a part)"
                                 : "no such audit part folder");
  const fs::path file = folder / "part.json";
  if (!fs::is_regular_file(file)) throw_file_error(file, "missing: not an audit part");
  const nlohmann::json j = read_json_file(file);
  if (!has_schema(j, kSchema)) throw_file_error(file, std::string("schema is not ") + kSchema);
  AuditPart part;
  part.folder = folder;
  sessions::AuditPass& pass = part.pass;
  try {
    const nlohmann::json& dataset = j.at("dataset");
    pass.dataset = dataset.at("path").get<std::string>();
    part.dataset_fields = dataset.at("fields").get<std::vector<std::string>>();
    part.dataset_shards = dataset.at("shards").get<std::size_t>();
    part.shard = parse_shard(j.at("part").at("shard").get<std::string>(), file.string() + ": part");
    if (j.at("part").at("first").get<std::size_t>() != part_first(part) ||
        j.at("part").at("last").get<std::size_t>() != part_last(part))
      throw_file_error(file, "part.first and part.last are not the shards of part " +
                                 part.shard.text() + " of " + std::to_string(part.dataset_shards));
    part.options = options_from(j.at("options"), file);
    pass.fields = j.at("fields").get<std::vector<std::string>>();
    pass.collision_flags = j.at("collision_flags").get<bool>();
    if (!std::is_sorted(pass.fields.begin(), pass.fields.end()) ||
        !std::binary_search(pass.fields.begin(), pass.fields.end(), part.options.metric))
      throw_file_error(file, "fields must be sorted and hold the metric");
    const std::size_t nf = pass.fields.size();
    for (const std::string& field : pass.fields) {
      std::vector<sessions::FieldFormat> formats;
      for (const auto& f : j.at("formats").at(field))
        formats.emplace_back(npy_type_of(f.at("dtype").get<std::string>(), file),
                             f.at("shape").get<std::vector<std::size_t>>());
      pass.distinct.push_back(std::move(formats));
    }
    std::size_t rows = 0;
    for (const auto& s : j.at("shards")) {
      sessions::PassShard shard;
      shard.number = s.at("number").get<int>();
      shard.rows = s.at("rows").get<std::size_t>();
      rows += shard.rows;
      const auto indices = s.at("formats").get<std::vector<std::uint32_t>>();
      if (indices.size() != nf)
        throw_file_error(file, "shard " + std::to_string(shard.number) + ": formats must hold " +
                                   std::to_string(nf) + " indices, one a field");
      for (std::size_t f = 0; f < nf; ++f) {
        if (indices[f] >= pass.distinct[f].size())
          throw_file_error(file, "shard " + std::to_string(shard.number) +
                                     ": a format index beyond formats." + pass.fields[f]);
        pass.formats.push_back(indices[f]);
      }
      const nlohmann::json& sums = s.at("shuffle");
      shard.shuffle.consecutive = sums.at("consecutive").get<double>();
      shard.shuffle.random = sums.at("random").get<double>();
      shard.shuffle.consecutive_pairs = sums.at("consecutive_pairs").get<std::size_t>();
      shard.shuffle.random_pairs = sums.at("random_pairs").get<std::size_t>();
      if (s.contains("files"))
        for (const auto& [field, path] : s.at("files").items()) {
          const auto f = std::lower_bound(pass.fields.begin(), pass.fields.end(), field);
          if (f == pass.fields.end() || *f != field)
            throw_file_error(file, "shard " + std::to_string(shard.number) +
                                       ": files names a field not read: " + field);
          shard.unusual_files.emplace_back(static_cast<std::uint32_t>(f - pass.fields.begin()),
                                           path.get<std::string>());
        }
      pass.shards.push_back(std::move(shard));
    }
    for (const auto& d : j.at("damaged"))
      pass.damaged.push_back({d.at("shard").get<int>(), d.at("file").get<std::string>(),
                              d.at("reason").get<std::string>()});
    const NpyArray metric = read_npy(folder / "metric.npy");
    const NpyArray collided = read_npy(folder / "collided.npy");
    if (metric.shape != std::vector<std::size_t>{rows} ||
        (metric.type != NpyType::kFloat32 && metric.type != NpyType::kFloat64))
      throw_file_error(folder / "metric.npy", "must be " + std::to_string(rows) +
                                                  " float32 or float64 values, the shards' rows");
    if (collided.shape != std::vector<std::size_t>{rows} || collided.type != NpyType::kUint8)
      throw_file_error(folder / "collided.npy",
                       "must be " + std::to_string(rows) + " uint8 values, the shards' rows");
    pass.metric = sessions::MetricValues(npy_as_doubles(metric));
    const auto flags = collided.values<std::uint8_t>();
    pass.collided.assign(flags.begin(), flags.end());
  } catch (const nlohmann::json::exception& e) {
    throw_file_error(file, std::string("not a complete ") + kSchema + " file: " + e.what());
  }
  return part;
}

AuditPart merge_audit_parts(std::vector<AuditPart> parts) {
  GS_CHECK(!parts.empty(), "at least one part to merge");
  for (const AuditPart& p : parts) {
    const std::string difference = first_difference(parts.front(), p);
    if (!difference.empty())
      throw_file_error(part_file(p), "a part of another audit: " + difference);
  }
  std::stable_sort(parts.begin(), parts.end(), [](const AuditPart& a, const AuditPart& b) {
    return std::pair(part_first(a), part_last(a)) < std::pair(part_first(b), part_last(b));
  });
  for (std::size_t i = 0; i < parts.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (parts[k].shard.index == parts[i].shard.index &&
          parts[k].shard.count == parts[i].shard.count)
        throw_file_error(part_file(parts[i]), "part " + parts[i].shard.text() +
                                                  " again: the same part as " +
                                                  part_file(parts[k]).string());
  const std::size_t m = parts.front().dataset_shards;
  const fs::path dataset = parts.front().pass.dataset;
  const auto shard_range = [](std::size_t first, std::size_t last) {
    return std::to_string(first) + " .. " + std::to_string(last - 1);
  };
  std::size_t next = 0;  // the first shard that no part so far holds
  const AuditPart* previous = nullptr;
  for (const AuditPart& p : parts) {
    if (part_first(p) == part_last(p)) continue;  // an empty part overlaps none
    if (part_first(p) < next)
      throw_file_error(part_file(p), "part " + p.shard.text() + " holds dataset shards " +
                                         shard_range(part_first(p), part_last(p)) +
                                         ", which overlap those of " +
                                         part_file(*previous).string() + " (" +
                                         shard_range(part_first(*previous), next) + ")");
    if (part_first(p) > next)
      throw_file_error(dataset, "no part given holds its shards " +
                                    shard_range(next, part_first(p)) + " (of 0 .. " +
                                    std::to_string(m - 1) + "): a part is missing");
    next = part_last(p);
    previous = &p;
  }
  if (next < m)
    throw_file_error(dataset, "no part given holds its shards " + shard_range(next, m) +
                                  " (of 0 .. " + std::to_string(m - 1) + "): a part is missing");
  const std::size_t n = parts.front().shard.count;
  if (std::all_of(parts.begin(), parts.end(),
                  [&](const AuditPart& p) { return p.shard.count == n; }))
    for (std::size_t i = 0; i < n; ++i)
      if (std::none_of(parts.begin(), parts.end(),
                       [&](const AuditPart& p) { return p.shard.index == i; }))
        throw_file_error(dataset, "part " + Shard{i, n}.text() +
                                      " is missing (it holds none of the shards, but may have "
                                      "failed)");
  AuditPart merged = std::move(parts.front());
  for (std::size_t i = 1; i < parts.size(); ++i) merged.pass.append(std::move(parts[i].pass));
  merged.shard = Shard{};
  merged.folder.clear();
  return merged;
}

void require_same_dataset(const AuditPart& part, const sessions::TensorDatasetReader& reader) {
  if (reader.shards().size() != part.dataset_shards || reader.fields() != part.dataset_fields)
    throw_file_error(
        reader.dir(),
        "has changed since its parts were audited: " + std::to_string(reader.shards().size()) +
            " shards now, " + std::to_string(part.dataset_shards) + " then, or other fields");
}

}  // namespace graspscope::exporting
