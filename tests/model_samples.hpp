#pragma once
// Random evaluation points of the shipped models, away from each model's singularities; the
// test factory shared by every model test.
#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include <stride/models/cart_pole.hpp>
#include <stride/models/contact_force_edges.hpp>
#include <stride/models/point_mass_acceleration_3d.hpp>
#include <stride/models/hanging_chain.hpp>
#include <stride/models/jerk_point_mass.hpp>
#include <stride/models/lipm_walking.hpp>
#include <stride/models/point_mass_3d.hpp>

namespace stride::models {

template <class M>
struct Point {
  std::array<double, M::nx> x{};
  std::array<double, M::nu> u{};
  std::array<double, M::np> p{};
};

inline double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// ---------------------------------------------------------------------------------------------
// Random evaluation points, away from each model's singularities.

inline Point<JerkPointMass> random_point(const JerkPointMass&, std::mt19937& rng) {
  Point<JerkPointMass> pt;
  for (double& v : pt.x) v = uniform(rng, -1, 1);
  for (double& v : pt.u) v = uniform(rng, -10, 10);
  for (double& v : pt.p) v = uniform(rng, -1, 1);
  return pt;
}

inline Point<LipmWalking> random_point(const LipmWalking&, std::mt19937& rng) {
  Point<LipmWalking> pt;
  for (double& v : pt.x) v = uniform(rng, -1, 1);
  for (double& v : pt.u) v = uniform(rng, -10, 10);
  const double yaw = uniform(rng, -1, 1), previous_yaw = uniform(rng, -1, 1);
  pt.p = {uniform(rng, -1, 1), uniform(rng, -1, 1), std::cos(yaw), std::sin(yaw),
          std::cos(previous_yaw), std::sin(previous_yaw)};
  pt.p[LipmWalking::leg_parameter] = uniform(rng, 0, 0.3);  // λ, σ of the three-mass CoP
  pt.p[LipmWalking::leg_parameter + 1] = uniform(rng, -0.05, 0.05);
  pt.p[LipmWalking::leg_parameter + 2] = uniform(rng, -0.05, 0.05);
  return pt;
}

inline Point<PointMass3d> random_point(const PointMass3d&, std::mt19937& rng) {
  Point<PointMass3d> pt;
  pt.x = {uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), uniform(rng, 0.8, 1.1),
          uniform(rng, -1, 1),     uniform(rng, -1, 1),     uniform(rng, -1, 1)};
  for (double& f : pt.u) f = uniform(rng, 0, 600);
  pt.p = {uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), uniform(rng, -0.05, 0.1),
          uniform(rng, 0, 1)};  // at_rest: any weight of the terminal rest
  for (int k = 0; k < 4; ++k) pt.p[4 + k] = uniform(rng, 0, 600);
  return pt;
}

template <int Feet, int Legs>
Point<ContactForceEdgesModel<Feet, Legs>> random_point(const ContactForceEdgesModel<Feet, Legs>&, std::mt19937& rng) {
  using M = ContactForceEdgesModel<Feet, Legs>;
  Point<M> pt;
  pt.x = {uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), uniform(rng, 0.8, 1.1),
          uniform(rng, -1, 1),     uniform(rng, -1, 1),     uniform(rng, -1, 1)};
  for (double& a : pt.u) a = uniform(rng, 0, 150);
  for (int foot = 0; foot < Feet; ++foot) {  // feet at different heights
    pt.p[static_cast<std::size_t>(3 * foot)] = uniform(rng, -0.3, 0.3);
    pt.p[static_cast<std::size_t>(3 * foot + 1)] = uniform(rng, -0.3, 0.3);
    pt.p[static_cast<std::size_t>(3 * foot + 2)] = uniform(rng, -0.05, 0.1);
  }
  pt.p[static_cast<std::size_t>(M::at_rest_parameter)] = uniform(rng, 0, 1);
  for (int l = 0; l < Legs; ++l)  // leg particles around the feet, accelerating
    for (int i = 0; i < 6; ++i)
      pt.p[static_cast<std::size_t>(M::leg_parameter + 6 * l + i)] =
          i < 3 ? uniform(rng, -0.3, 0.3) + (i == 2 ? 0.3 : 0.0) : uniform(rng, -5, 5);
  for (int i = 0; i < M::nu; ++i) pt.p[static_cast<std::size_t>(M::np - M::nu + i)] = uniform(rng, 0, 150);
  return pt;
}

inline Point<PointMassAcceleration3d> random_point(const PointMassAcceleration3d&, std::mt19937& rng) {
  Point<PointMassAcceleration3d> pt;
  pt.x = {uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), uniform(rng, 0.8, 1.1),
          uniform(rng, -1, 1),     uniform(rng, -1, 1),     uniform(rng, -1, 1)};
  for (double& a : pt.u) a = uniform(rng, -3, 3);
  pt.p = {uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), uniform(rng, -0.05, 0.1), uniform(rng, 0, 1),
          uniform(rng, -3, 3),     uniform(rng, -3, 3),     uniform(rng, -3, 3)};
  return pt;
}

inline Point<CartPole> random_point(const CartPole&, std::mt19937& rng) {
  Point<CartPole> pt;
  pt.x = {uniform(rng, -2, 2), uniform(rng, -std::numbers::pi, std::numbers::pi),
          uniform(rng, -3, 3), uniform(rng, -5, 5)};
  pt.u = {uniform(rng, -80, 80)};
  return pt;
}

// Chain points 0.05–0.15 m apart, so no spring has length near zero.
template <int NMF>
Point<HangingChain<NMF>> random_point(const HangingChain<NMF>&, std::mt19937& rng) {
  Point<HangingChain<NMF>> pt;
  double pos[3] = {0, 0, 0};
  for (int i = 0; i < NMF; ++i) {
    for (int j = 0; j < 3; ++j) {
      pos[j] += (rng() % 2 ? 1 : -1) * uniform(rng, 0.05, 0.15) / std::sqrt(3.0);
      pt.x[6 * i + j] = pos[j];
      pt.x[6 * i + 3 + j] = uniform(rng, -1, 1);
    }
  }
  for (double& v : pt.u) v = uniform(rng, -10, 10);
  for (double& v : pt.p) v = uniform(rng, -1, 1);
  return pt;
}

}  // namespace stride::models
