// roam/roam.hpp — everything of roam's core. Header-only C++17; no heap, no exceptions, no RTTI,
// no virtual dispatch; Eigen fixed-size types only; templated on the scalar S and dimension D.
//
//   #include <roam/roam.hpp>
//   roam::Scene<float, 2, 4> scene;                 // at most 4 obstacles, no allocation
//   scene.dynamics.attractor << 4.f, 1.f;
//   roam::Obstacle<float, 2> ellipse;
//   ellipse.center << 1.f, 0.5f;  ellipse.semi_axes << 1.f, 2.f;
//   ellipse.rotation = roam::rotation_2d(0.5236f);
//   scene.obstacles.push_back(ellipse);
//   roam::Result<float, 2> r = roam::evaluate(scene, roam::Vector<float, 2>(-2.f, 0.f));
//   if (r.ok()) command(r.velocity);                 // else: zero velocity, see r.status
//
// Headers, one concept each: math (scalar functions), pose, obstacle (Γ, normal, reference),
// obstacle_set, linear_dynamics, directional_space, rotational_avoider (ROAM),
// modulation_avoider (baseline), scene (a whole problem), learned_model (K-Means cluster
// models from tables), status (errors as values), kinematic_chain (serial arms: FK, Jacobian),
// joint_velocity_solver (task velocity → joint velocities, IK, link clearance), arm_controller
// (one control cycle of an arm: FK → field → joint velocities → link check).
#ifndef ROAM_ROAM_HPP_INCLUDED
#define ROAM_ROAM_HPP_INCLUDED

#include "roam/arm_controller.hpp"
#include "roam/directional_space.hpp"
#include "roam/joint_velocity_solver.hpp"
#include "roam/kinematic_chain.hpp"
#include "roam/learned_model.hpp"
#include "roam/linear_dynamics.hpp"
#include "roam/math.hpp"
#include "roam/modulation_avoider.hpp"
#include "roam/obstacle.hpp"
#include "roam/obstacle_set.hpp"
#include "roam/pose.hpp"
#include "roam/rotational_avoider.hpp"
#include "roam/scene.hpp"
#include "roam/scene_table.hpp"
#include "roam/status.hpp"

#endif  // ROAM_ROAM_HPP_INCLUDED
