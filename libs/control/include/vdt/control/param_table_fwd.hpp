#pragma once
// The parameter-table type, declared for the Params structs' headers (the table itself: param_table.hpp).
namespace vdt::control {
template <class P>
struct ParamSet;
}  // namespace vdt::control
