#include "firmware/mpc/convex_mpc.hpp"

namespace rmpwbc::mpc {

template class ConvexMpc<kDefaultHorizon>;

}  // namespace rmpwbc::mpc
