// docs/CONTROL_PARAMETERS.md, written from the parameter tables (control-params-doc writes it, a test checks
// that the committed file is what the tables give, so the reference cannot drift from the code).
#include "vdt/control/gains.hpp"
#include "vdt/control/param_table.hpp"

namespace vdt::control {

std::string control_parameters_markdown() {
  ParamDoc doc;
  document_params(ControlGains::table(), ControlGains{}, "", doc);
  return "# KP-2 autopilot parameters\n"
         "\n"
         "<!-- Generated from the parameter tables in libs/control by control-params-doc; do not edit by "
         "hand.\n"
         "     Regenerate: build/bin/control-params-doc --output docs/CONTROL_PARAMETERS.md\n"
         "     test_control_params fails while this file differs from the tables. -->\n"
         "\n"
         "Every key of a gains file (`config/control/kp2_gains.yaml`, loaded by "
         "`control::load_control_gains_file`; "
         "docs/CONTROL.md says what the controllers do). Every key is optional: a file overwrites only what "
         "it "
         "lists, the default is the value in code. Keys are written in the unit shown; angles are degrees in "
         "the "
         "file (keys ending in `_deg`, `_deg_s`) and radians inside. A value outside its range, a rule "
         "between "
         "two keys broken, an unknown word or an unknown key is refused with the file, line, key and the "
         "bound in "
         "the key's own unit. The same tables check a set built in code (`ControlParameterError`). "
         "`torque_scale_nm` is a list of three (roll, pitch, yaw), each within the range.\n" +
         params_markdown(doc);
}

}  // namespace vdt::control
