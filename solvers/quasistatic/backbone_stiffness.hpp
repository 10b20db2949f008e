#pragma once
// The stiffness of a packing's backbone at its current state, for analyses that need the
// matrix itself (the elastic moduli of issue 25: C = C_affine - Xi^T K^-1 Xi) rather than
// Newton's steps. The same NetworkModel assembly as Newton's, with the same unknowns
// (unknowns.hpp): rattlers left out (not moved), translations removed by the pinned grain.
//
// Units and scaling (network_model.hpp): q~ = (y, a theta, L_a e_a), f~ = (f_y, f_theta / a,
// f_e,a / L_a), K~ = -df~/dq~, N/m. The cell unknowns are the three diagonal strains of the
// periodic cell (the cell is diagonal): the strain columns here are those three; shear
// strains are not unknowns of the network model.
#include <Eigen/Dense>
#include <vector>

#include "model/packing.hpp"
#include "quasistatic/network_model.hpp"

namespace granpack {

struct BackboneStiffness {
  SparseMatrix stiffness;  // K~ over every unknown, grains first, the 3 cell dofs last
  int cell_dof = 0;        // first cell dof (= dofs - 3)
  std::vector<int> translation_dof, rotation_dof;  // per grain, first dof (-1: none)
  std::vector<char> active;                        // per grain: 1 for the backbone's grains
  int pinned = -1;                                 // grain whose translations are fixed
  int rattlers = 0;
  bool frictional = false;  // rotations are unknowns (mu > 0)
  bool symmetric = false;   // mu = 0: the enthalpy Hessian (mu > 0: in general unsymmetric)
  Vec3 cell_length = Vec3::Zero();  // L_a, m (q~_e,a = L_a e_a)
  double diameter = 0.0;            // a, m (q~_theta = a theta)

  int dofs() const { return cell_dof + 3; }
  // K_gg: the grains' block (displacements and scaled rotations), cell_dof x cell_dof.
  SparseMatrix grain_block() const { return stiffness.topLeftCorner(cell_dof, cell_dof); }
  // Xi: the strain columns, K~ restricted to the grains' rows and the cell's columns
  // (cell_dof x 3; per unit L_a e_a: multiply column a by L_a for per unit strain).
  Eigen::MatrixXd strain_columns() const {
    return Eigen::MatrixXd(stiffness.block(0, cell_dof, cell_dof, 3));
  }
  // K_ee: the cell's block (3 x 3), the affine response with the pressure term.
  Eigen::Matrix3d cell_block() const {
    return Eigen::MatrixXd(stiffness.block(cell_dof, cell_dof, 3, 3));
  }
};

// Assembles K~ at the packing's current state and pressure (Pa): the contacts it has, with
// the stick/slip statuses the stored tangential forces give (network_model.hpp,
// begin_increment). skin: neighbour-search skin in mean diameters; backbone_threshold as
// in select_unknowns (0: every touching contact counts).
BackboneStiffness assemble_backbone_stiffness(const Packing& packing, double pressure,
                                              double skin = 0.1, double backbone_threshold = 0.0);

// The same from a model evaluated with its stiffness at `packing` (its unknowns set, e.g.
// by prepare_backbone; the elastic moduli set statuses and free rattlers first).
BackboneStiffness backbone_stiffness(const NetworkModel& model, const Packing& packing,
                                     int rattlers);

// Sets the model's unknowns to the backbone of its current contacts (no grain moved) and
// evaluates with the stiffness: what assemble_backbone_stiffness and the stiffness check
// (stiffness_checker.hpp) start from. Returns the rattler count.
int prepare_backbone(NetworkModel& model, const Packing& packing, double backbone_threshold);

}  // namespace granpack
