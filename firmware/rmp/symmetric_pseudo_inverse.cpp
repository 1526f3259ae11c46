// The instantiations declared extern at the end of symmetric_pseudo_inverse.hpp.
#include "firmware/rmp/symmetric_pseudo_inverse.hpp"

namespace rmpwbc::rmp {

template int symmetricPseudoInverse(const SymmetricMatrix<3>&, SymmetricMatrix<3>&, const PseudoInverseSettings&);
template int symmetricPseudoInverse(const SymmetricMatrix<6>&, SymmetricMatrix<6>&, const PseudoInverseSettings&);
template int symmetricPseudoInverse(const SymmetricMatrix<12>&, SymmetricMatrix<12>&, const PseudoInverseSettings&);
template int symmetricPseudoInverse(const SymmetricMatrix<18>&, SymmetricMatrix<18>&, const PseudoInverseSettings&);
template int symmetricPseudoInverse(const SymmetricMatrix<Eigen::Dynamic, 6>&, SymmetricMatrix<Eigen::Dynamic, 6>&,
                                    const PseudoInverseSettings&);
template int symmetricPseudoInverse(const SymmetricMatrix<Eigen::Dynamic, 12>&, SymmetricMatrix<Eigen::Dynamic, 12>&,
                                    const PseudoInverseSettings&);

}  // namespace rmpwbc::rmp
