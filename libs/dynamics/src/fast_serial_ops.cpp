#include "fast_serial_ops.hpp"

#include <nvector/nvector_serial.h>

#include <cmath>

// Each function mirrors its namesake in SUNDIALS' nvector_serial.c (same branches, same operation order);
// only the compiler flags differ.
namespace vdt::dynamics::detail {
namespace {

using Real = sunrealtype;

sunindextype length(N_Vector v) {
  return static_cast<N_VectorContent_Serial>(v->content)->length;
}
Real* data(N_Vector v) {
  return static_cast<N_VectorContent_Serial>(v->content)->data;
}

void axpy(Real a, N_Vector x, N_Vector y) {
  const sunindextype n = length(x);
  const Real* xd = data(x);
  Real* yd = data(y);
  if (a == 1.0) {
    for (sunindextype i = 0; i < n; ++i) yd[i] += xd[i];
    return;
  }
  if (a == -1.0) {
    for (sunindextype i = 0; i < n; ++i) yd[i] -= xd[i];
    return;
  }
  for (sunindextype i = 0; i < n; ++i) yd[i] += a * xd[i];
}

void linear_sum(Real a, N_Vector x, Real b, N_Vector y, N_Vector z) {
  if (b == 1.0 && z == y) return axpy(a, x, y);
  if (a == 1.0 && z == x) return axpy(b, y, x);
  const sunindextype n = length(x);
  Real* zd = data(z);
  if (a == 1.0 && b == 1.0) {
    const Real *xd = data(x), *yd = data(y);
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
    return;
  }
  bool test = false;
  if ((test = (a == 1.0 && b == -1.0)) || (a == -1.0 && b == 1.0)) {
    const Real* v2 = data(test ? x : y);
    const Real* v1 = data(test ? y : x);
    for (sunindextype i = 0; i < n; ++i) zd[i] = v2[i] - v1[i];
    return;
  }
  if ((test = (a == 1.0)) || b == 1.0) {
    const Real c = test ? b : a;
    const Real* v1 = data(test ? y : x);
    const Real* v2 = data(test ? x : y);
    for (sunindextype i = 0; i < n; ++i) zd[i] = (c * v1[i]) + v2[i];
    return;
  }
  if ((test = (a == -1.0)) || b == -1.0) {
    const Real c = test ? b : a;
    const Real* v1 = data(test ? y : x);
    const Real* v2 = data(test ? x : y);
    for (sunindextype i = 0; i < n; ++i) zd[i] = (c * v1[i]) - v2[i];
    return;
  }
  const Real *xd = data(x), *yd = data(y);
  if (a == b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
    return;
  }
  if (a == -b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
    return;
  }
  for (sunindextype i = 0; i < n; ++i) zd[i] = (a * xd[i]) + (b * yd[i]);
}

void constant(Real c, N_Vector z) {
  const sunindextype n = length(z);
  Real* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c;
}

void prod(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = length(x);
  const Real *xd = data(x), *yd = data(y);
  Real* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}

void div(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = length(x);
  const Real *xd = data(x), *yd = data(y);
  Real* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] / yd[i];
}

void scale(Real c, N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  Real* zd = data(z);
  const Real* xd = data(x);
  if (z == x) {
    for (sunindextype i = 0; i < n; ++i) zd[i] *= c;
  } else if (c == 1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i];
  } else if (c == -1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = -xd[i];
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
  }
}

void abs_values(N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::fabs(xd[i]);
}

void inv(N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = 1.0 / xd[i];
}

void add_const(N_Vector x, Real b, N_Vector z) {
  const sunindextype n = length(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

Real dot(N_Vector x, N_Vector y) {
  const sunindextype n = length(x);
  const Real *xd = data(x), *yd = data(y);
  Real sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) sum += xd[i] * yd[i];
  return sum;
}

Real max_norm(N_Vector x) {
  const sunindextype n = length(x);
  const Real* xd = data(x);
  Real max = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    if (std::fabs(xd[i]) > max) max = std::fabs(xd[i]);
  }
  return max;
}

Real wsqrsum(N_Vector x, N_Vector w) {
  const sunindextype n = length(x);
  const Real *xd = data(x), *wd = data(w);
  Real sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    const Real p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

Real wrms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(wsqrsum(x, w) / static_cast<Real>(length(x)));
}

Real min_value(N_Vector x) {
  const sunindextype n = length(x);
  const Real* xd = data(x);
  Real min = xd[0];
  for (sunindextype i = 1; i < n; ++i) {
    if (xd[i] < min) min = xd[i];
  }
  return min;
}

void compare(Real c, N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = (std::fabs(xd[i]) >= c) ? 1.0 : 0.0;
}

booleantype inv_test(N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  booleantype no_zero = SUNTRUE;
  for (sunindextype i = 0; i < n; ++i) {
    if (xd[i] == 0.0) {
      no_zero = SUNFALSE;
    } else {
      zd[i] = 1.0 / xd[i];
    }
  }
  return no_zero;
}

int linear_combination(int nvec, Real* c, N_Vector* x, N_Vector z) {
  if (nvec < 1) return -1;
  if (nvec == 1) {
    scale(c[0], x[0], z);
    return 0;
  }
  if (nvec == 2) {
    linear_sum(c[0], x[0], c[1], x[1], z);
    return 0;
  }
  const sunindextype n = length(z);
  Real* zd = data(z);
  if (x[0] == z && c[0] == 1.0) {
    for (int i = 1; i < nvec; ++i) {
      const Real* xd = data(x[i]);
      for (sunindextype j = 0; j < n; ++j) zd[j] += c[i] * xd[j];
    }
    return 0;
  }
  if (x[0] == z) {
    for (sunindextype j = 0; j < n; ++j) zd[j] *= c[0];
  } else {
    const Real* xd = data(x[0]);
    for (sunindextype j = 0; j < n; ++j) zd[j] = c[0] * xd[j];
  }
  for (int i = 1; i < nvec; ++i) {
    const Real* xd = data(x[i]);
    for (sunindextype j = 0; j < n; ++j) zd[j] += c[i] * xd[j];
  }
  return 0;
}

int scale_add_multi(int nvec, Real* a, N_Vector x, N_Vector* y, N_Vector* z) {
  if (nvec < 1) return -1;
  if (nvec == 1) {
    linear_sum(a[0], x, 1.0, y[0], z[0]);
    return 0;
  }
  const sunindextype n = length(x);
  const Real* xd = data(x);
  if (y == z) {
    for (int i = 0; i < nvec; ++i) {
      Real* yd = data(y[i]);
      for (sunindextype j = 0; j < n; ++j) yd[j] += a[i] * xd[j];
    }
    return 0;
  }
  for (int i = 0; i < nvec; ++i) {
    const Real* yd = data(y[i]);
    Real* zd = data(z[i]);
    for (sunindextype j = 0; j < n; ++j) zd[j] = a[i] * xd[j] + yd[j];
  }
  return 0;
}

int linear_sum_array(int nvec, Real a, N_Vector* x, Real b, N_Vector* y, N_Vector* z) {
  if (nvec < 1) return -1;
  // Element by element this is linear_sum on each triple: the special cases depend only on a, b and on
  // which arrays alias, never on the vector index.
  for (int i = 0; i < nvec; ++i) {
    if (b == 1.0 && z == y) {
      axpy(a, x[i], y[i]);
    } else if (a == 1.0 && z == x) {
      axpy(b, y[i], x[i]);
    } else {
      linear_sum(a, x[i], b, y[i], z[i]);
    }
  }
  return 0;
}

int scale_array(int nvec, Real* c, N_Vector* x, N_Vector* z) {
  if (nvec < 1) return -1;
  if (nvec == 1) {
    scale(c[0], x[0], z[0]);
    return 0;
  }
  const sunindextype n = length(z[0]);
  for (int i = 0; i < nvec; ++i) {
    const Real* xd = data(x[i]);
    Real* zd = data(z[i]);
    if (x == z) {
      for (sunindextype j = 0; j < n; ++j) zd[j] *= c[i];
    } else {
      for (sunindextype j = 0; j < n; ++j) zd[j] = c[i] * xd[j];
    }
  }
  return 0;
}

int const_array(int nvec, Real c, N_Vector* z) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) constant(c, z[i]);
  return 0;
}

int wrms_norm_array(int nvec, N_Vector* x, N_Vector* w, Real* nrm) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) nrm[i] = wrms_norm(x[i], w[i]);
  return 0;
}

}  // namespace

void install_fast_serial_ops(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = linear_sum;
  ops->nvconst = constant;
  ops->nvprod = prod;
  ops->nvdiv = div;
  ops->nvscale = scale;
  ops->nvabs = abs_values;
  ops->nvinv = inv;
  ops->nvaddconst = add_const;
  ops->nvdotprod = dot;
  ops->nvmaxnorm = max_norm;
  ops->nvwrmsnorm = wrms_norm;
  ops->nvmin = min_value;
  ops->nvcompare = compare;
  ops->nvinvtest = inv_test;
  ops->nvdotprodlocal = dot;
  ops->nvmaxnormlocal = max_norm;
  ops->nvminlocal = min_value;
  ops->nvinvtestlocal = inv_test;
  ops->nvwsqrsumlocal = wsqrsum;
  // The fused and array operations are installed only where the library had them enabled, so CVODE takes
  // the same code paths as before.
  if (ops->nvlinearcombination) ops->nvlinearcombination = linear_combination;
  if (ops->nvscaleaddmulti) ops->nvscaleaddmulti = scale_add_multi;
  if (ops->nvlinearsumvectorarray) ops->nvlinearsumvectorarray = linear_sum_array;
  if (ops->nvscalevectorarray) ops->nvscalevectorarray = scale_array;
  if (ops->nvconstvectorarray) ops->nvconstvectorarray = const_array;
  if (ops->nvwrmsnormvectorarray) ops->nvwrmsnormvectorarray = wrms_norm_array;
}

}  // namespace vdt::dynamics::detail
