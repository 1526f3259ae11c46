// The compiled parts of Boost.Asio and Boost.Beast, once for this library (BOOST_ASIO_SEPARATE_COMPILATION and
// BOOST_BEAST_SEPARATE_COMPILATION, set in CMakeLists.txt): the other files only declare them, which keeps their
// compile times down on this machine. GCC 12 flags a potential null dereference inside Asio's scheduler when it is
// inlined (a false positive -isystem cannot silence, as with Eigen's packet code under -march): this file alone is
// compiled without -Wnull-dereference.
#include <boost/asio/impl/src.hpp>
#include <boost/beast/src.hpp>
