#pragma once

#include <sundials/sundials_nvector.h>

namespace vdt::dynamics::detail {

// Replaces the arithmetic operations of a serial N_Vector with compiled-in equivalents. Debian 12 ships
// SUNDIALS 6.4 built without optimisation (-O0), so each 25-element vector operation costs ~600 instructions
// and CVODE's vector work outweighed the vehicle model itself. The replacements keep every special case and
// the order of every floating-point operation of nvector_serial.c, so results are bit-identical; clones made
// by CVODE copy the operation table and inherit them.
void install_fast_serial_ops(N_Vector v);

}  // namespace vdt::dynamics::detail
