// The ground contact model: a spring-damper in the normal direction plus Coulomb friction, expressed in ODE's
// terms (per-contact ERP and CFM).
//
// ODE's constraint with error-reduction parameter ERP and constraint-force mixing CFM behaves, for a time step h,
// exactly like an implicit spring of stiffness k and damper c when
//     ERP = h k / (h k + c),      CFM = 1 / (h k + c).
// So we choose physical numbers (k, c) and derive ERP/CFM for the step in use: changing the step keeps the same
// contact physics. Defaults, for Pat (5.4 kg on two point feet):
//   k = 5e4 N/m  -> static sink about 27 N / 5e4 = 0.5 mm per foot, contact frequency sqrt(k / 2.7 kg) = 22 Hz;
//   c = 500 N s/m -> damping ratio c / (2 sqrt(k m)) = 0.7 for the 2.7 kg per foot, no bounce;
//   mu = 0.8      -> the controller assumes 0.7 (data sheet, WBIC); the ground is slightly better than assumed.
// Friction uses ODE's friction pyramid with the bound proportional to the normal force (dContactApprox1), two
// directions. At most `max_contacts_per_pair` contact points are generated per geometry pair (a sphere on a plane
// gives one, a capsule on a plane up to two).
#pragma once

namespace rmpwbc::sim {

struct ContactParameters {
  double stiffness = 5.0e4;      // N/m
  double damping = 500.0;        // N s/m
  double friction = 0.8;         // Coulomb coefficient (pyramid)
  int max_contacts_per_pair = 4;

  [[nodiscard]] double erp(double time_step) const {
    return time_step * stiffness / (time_step * stiffness + damping);
  }
  [[nodiscard]] double cfm(double time_step) const { return 1.0 / (time_step * stiffness + damping); }
};

}  // namespace rmpwbc::sim
