// Pinocchio per-call times on a robot from its URDF file, in C++ (no Python):
// aba, rnea, crba and computeABADerivatives, each in its own timed loop.
// usage: bench_pin_robot ROBOT.urdf fixed|free STATE.txt CALLS BLOCKS
// STATE.txt: nq q values, nv v values, nv tau values, nv a values.
// Prints one line per block: "aba rnea crba derivatives" in microseconds per
// call, then "aba" and the accelerations at the state.
#include <pinocchio/multibody.hpp>
#include <pinocchio/parsers/urdf.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

using namespace pinocchio;

template <typename F> double per_call(long n, F f) {
  auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < n; k++) f();
  auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(t1 - t0).count() / n * 1e6;
}

int main(int argc, char** argv) {
  if (argc < 6) { std::fprintf(stderr, "usage\n"); return 2; }
  Model model;
  if (std::strcmp(argv[2], "free") == 0) pinocchio::urdf::buildModel(argv[1], JointModelFreeFlyer(), model);
  else pinocchio::urdf::buildModel(argv[1], model);
  const long n = std::atol(argv[4]);
  const int blocks = std::atoi(argv[5]);
  Data data(model);
  Eigen::VectorXd q(model.nq), v(model.nv), tau(model.nv), a(model.nv);
  std::ifstream f(argv[3]);
  for (int i = 0; i < model.nq; i++) f >> q[i];
  for (int i = 0; i < model.nv; i++) f >> v[i];
  for (int i = 0; i < model.nv; i++) f >> tau[i];
  for (int i = 0; i < model.nv; i++) f >> a[i];
  double sink = 0;
  for (int k = 0; k < 1000; k++) { aba(model, data, q, v, tau); sink += data.ddq[0]; }
  for (int b = 0; b < blocks; b++) {
    double t_aba = per_call(n, [&] { aba(model, data, q, v, tau); sink += data.ddq[0]; });
    double t_rnea = per_call(n, [&] { rnea(model, data, q, v, a); sink += data.tau[0]; });
    double t_crba = per_call(n, [&] { crba(model, data, q); sink += data.M(0, 0); });
    double t_der = per_call(n / 4 + 1, [&] { computeABADerivatives(model, data, q, v, tau); sink += data.ddq_dq(0, 0); });
    std::printf("%.6f %.6f %.6f %.6f\n", t_aba, t_rnea, t_crba, t_der);
  }
  aba(model, data, q, v, tau);
  std::printf("aba");
  for (int i = 0; i < model.nv; i++) std::printf(" %.17g", data.ddq[i]);
  std::printf("\nsink %g\n", sink);
  return 0;
}
