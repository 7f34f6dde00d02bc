# Fuses aerodynamic datasets into an AeroDB by EHK (docs/SURROGATE_TRAINER.md): the training spec, the samples of
# each table, the fits, the tables written into a base database, the report and the advice for the next CFD cases.
vdt_add_library(vdt_aero_fusion
  SOURCES
    src/spec.cpp
    src/training_data.cpp
    src/fused_model.cpp
    src/trainer.cpp
    src/assemble.cpp
    src/report.cpp
    src/advice.cpp
  DEPS vdt::aero vdt::aero_data vdt::surrogate
  PRIVATE_DEPS vdt::config vdt::hash vdt::plot nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(vdt_aero_fusion PRIVATE VDT_VERSION="${PROJECT_VERSION}")
