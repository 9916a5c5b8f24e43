// Ferrari-Canny evaluations per second on one core, for bench/epsilon.sh: random grasps through
// a mesh (seeded), written with the mesh for the Python peer, then timed as single evaluations
// (contacts + wrenches + hull) and as robust epsilons over 25 perturbations.
//   bench_epsilon MESH WORKDIR GRASPS SECONDS
// writes WORKDIR/mesh.obj, WORKDIR/grasps.npy (N x 7: centre, axis, width), WORKDIR/eps.npy, and
// prints "evaluations_per_s=... robust_grasps_per_s=... positive=... triangles=...".
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <vector>

#include "graspscope/core/npy.hpp"
#include "graspscope/core/parallel.hpp"
#include "graspscope/core/random_stream.hpp"
#include "graspscope/render/mesh_io.hpp"
#include "graspscope/sessions/ferrari_canny.hpp"
#include "graspscope/sessions/robust_epsilon.hpp"

using namespace graspscope;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: bench_epsilon MESH WORKDIR GRASPS SECONDS\n");
    return 2;
  }
  set_thread_count(1);  // one core, as the Python peer: robust_ferrari_canny would use every core
  const std::filesystem::path work = argv[2];
  const std::size_t n = std::strtoul(argv[3], nullptr, 10);
  const double seconds = std::atof(argv[4]);
  const render::TriangleMesh mesh = render::load_mesh(argv[1]).mesh;
  render::write_mesh(mesh, work / "mesh.obj");
  const render::TriangleMesh written = render::load_mesh(work / "mesh.obj").mesh;
  const sessions::GraspableObject object(written);

  // Centres scattered about the centre of mass, random axes, jaws opened past the whole object.
  const Eigen::AlignedBox3d box = render::bounding_box(written);
  const double size = box.sizes().maxCoeff();
  std::mt19937_64 random(17);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> rows;
  std::vector<sessions::JawGrasp> grasps;
  for (std::size_t i = 0; i < n; ++i) {
    sessions::JawGrasp g;
    g.center = object.center_of_mass() +
               0.15 * size * Eigen::Vector3d(normal(random), normal(random), normal(random));
    g.axis = Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized();
    g.width = 1.05 * box.sizes().norm();
    grasps.push_back(g);
    rows.insert(rows.end(), {g.center.x(), g.center.y(), g.center.z(), g.axis.x(), g.axis.y(),
                             g.axis.z(), g.width});
  }
  write_npy(work / "grasps.npy", make_npy(NpyType::kFloat64, {n, 7}, rows.data()));

  const sessions::FerrariCannyParams params;
  std::vector<double> eps(n);
  std::size_t evaluations = 0, positive = 0;
  const auto start = Clock::now();
  double elapsed = 0.0;
  do {
    for (std::size_t i = 0; i < n; ++i)
      eps[i] = sessions::ferrari_canny(object, grasps[i], params).epsilon;
    evaluations += n;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < seconds);
  for (double e : eps) positive += e > 0;
  write_npy(work / "eps.npy", make_npy(NpyType::kFloat64, {n}, eps.data()));

  // Robust: 25 perturbations per grasp, drawn inside the timed loop as a run would.
  RandomStream perturbations(5);
  std::size_t robust = 0;
  const auto robust_start = Clock::now();
  double robust_elapsed = 0.0;
  volatile double sink = 0.0;
  do {
    for (std::size_t i = 0; i < n; ++i) {
      sink = sink + sessions::robust_ferrari_canny(
                        object, grasps[i], params,
                        sessions::sample_perturbations({}, params.friction, perturbations))
                        .mean;
    }
    robust += n;
    robust_elapsed = std::chrono::duration<double>(Clock::now() - robust_start).count();
  } while (robust_elapsed < seconds);

  std::printf("evaluations_per_s=%.1f robust_grasps_per_s=%.1f positive=%zu triangles=%zu\n",
              evaluations / elapsed, robust / robust_elapsed, positive, written.triangles.size());
  return 0;
}
