// Pinocchio's side of the rigid-body benchmark (`multibody_bench` prints ours): RNEA, ABA, CRBA
// and the RNEA and ABA derivatives on Solo-12 (free-flyer, example-robot-data's solo12.urdf,
// written as text by pinocchio_dump_model.py since the wheel ships no urdfdom headers) and
// on a 30-joint fixed-base chain built exactly as `chain30` in the Rust benchmark: joint k about
// z, y, x (k mod 3), placed 0.1 m along z from its parent, link mass 1 kg, CoM (0, 0, 0.05),
// rotational inertia diag(0.01, 0.01, 0.005) about the CoM. One line of JSON per (model,
// algorithm): the minimum over batches of the mean time per call, in microseconds, over a fixed
// set of 16 random states. Recipe (the `pin` wheel's headers, compiled natively): see
// docs/multibody.md, "Timings against Pinocchio".
#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody/joint.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

using namespace pinocchio;

static Model chain30() {
  Model m;
  JointIndex parent = 0;
  for (int k = 0; k < 30; ++k) {
    SE3 placement(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, k == 0 ? 0.0 : 0.1));
    std::string name = "j" + std::to_string(k);
    JointIndex id;
    if (k % 3 == 0) id = m.addJoint(parent, JointModelRZ(), placement, name);
    else if (k % 3 == 1) id = m.addJoint(parent, JointModelRY(), placement, name);
    else id = m.addJoint(parent, JointModelRX(), placement, name);
    Inertia I(1.0, Eigen::Vector3d(0, 0, 0.05), Eigen::Vector3d(0.01, 0.01, 0.005).asDiagonal().toDenseMatrix());
    m.appendBodyToJoint(id, I, SE3::Identity());
    parent = id;
  }
  return m;
}

/// The model written by pinocchio_dump_model.py.
static Model read_model(const char *path) {
  std::ifstream in(path);
  Model m;
  double parent;
  std::string kind;
  int k = 0;
  while (in >> parent >> kind) {
    double r[9], t[3], mass, c[3], i[6];
    for (double &x : r) in >> x;
    for (double &x : t) in >> x;
    in >> mass;
    for (double &x : c) in >> x;
    for (double &x : i) in >> x;
    Eigen::Matrix3d R;
    R << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
    SE3 placement(R, Eigen::Vector3d(t[0], t[1], t[2]));
    std::string name = "j" + std::to_string(k++);
    auto p = static_cast<JointIndex>(parent);
    JointIndex id;
    if (kind == "FF") id = m.addJoint(p, JointModelFreeFlyer(), placement, name);
    else if (kind == "RX") id = m.addJoint(p, JointModelRX(), placement, name);
    else if (kind == "RY") id = m.addJoint(p, JointModelRY(), placement, name);
    else id = m.addJoint(p, JointModelRZ(), placement, name);
    Eigen::Matrix3d I;
    I << i[0], i[1], i[2], i[1], i[3], i[4], i[2], i[4], i[5];
    m.appendBodyToJoint(id, Inertia(mass, Eigen::Vector3d(c[0], c[1], c[2]), I), SE3::Identity());
  }
  return m;
}

static double min_us(const std::function<void(int)> &f, int states) {
  using clock = std::chrono::steady_clock;
  int n = 1;
  for (;;) {  // calls per batch: about 2 ms
    auto t0 = clock::now();
    for (int i = 0; i < n; ++i) f(i % states);
    double dt = std::chrono::duration<double>(clock::now() - t0).count();
    if (dt > 2e-3) break;
    n *= 2;
  }
  double best = std::numeric_limits<double>::infinity();
  for (int b = 0; b < 200; ++b) {
    auto t0 = clock::now();
    for (int i = 0; i < n; ++i) f(i % states);
    double us = std::chrono::duration<double, std::micro>(clock::now() - t0).count() / n;
    if (us < best) best = us;
  }
  return best;
}

static void run(const char *name, const Model &model) {
  Data data(model);
  const int S = 16;
  std::srand(7);
  std::vector<Eigen::VectorXd> qs, vs, as, taus;
  Eigen::VectorXd lo = -Eigen::VectorXd::Ones(model.nq), hi = Eigen::VectorXd::Ones(model.nq);
  for (int s = 0; s < S; ++s) {
    qs.push_back(randomConfiguration(model, lo, hi));
    vs.push_back(Eigen::VectorXd::Random(model.nv));
    as.push_back(Eigen::VectorXd::Random(model.nv));
    taus.push_back(Eigen::VectorXd::Random(model.nv));
  }
  const std::pair<const char *, std::function<void(int)>> algos[] = {
      {"rnea", [&](int s) { rnea(model, data, qs[s], vs[s], as[s]); }},
      {"aba", [&](int s) { aba(model, data, qs[s], vs[s], taus[s], Convention::WORLD); }},
      {"crba", [&](int s) { crba(model, data, qs[s], Convention::WORLD); }},
      {"rnea_derivatives", [&](int s) { computeRNEADerivatives(model, data, qs[s], vs[s], as[s]); }},
      {"aba_derivatives", [&](int s) { computeABADerivatives(model, data, qs[s], vs[s], taus[s]); }},
  };
  for (const auto &a : algos) {
    std::printf("{\"model\": \"%s\", \"algorithm\": \"%s\", \"us\": %.4f}\n", name, a.first, min_us(a.second, S));
    std::fflush(stdout);
  }
}

int main(int argc, char **argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s SOLO12_TXT (from pinocchio_dump_model.py)\n", argv[0]);
    return 2;
  }
  Model solo = read_model(argv[1]);
  if (solo.nv != 18) {
    std::fprintf(stderr, "%s: expected Solo-12 (nv = 18), read nv = %d\n", argv[1], solo.nv);
    return 2;
  }
  run("solo12", solo);
  run("chain30", chain30());
  return 0;
}
