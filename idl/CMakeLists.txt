# Every message type of AAM-VDT. fastddsgen turns idl/*.idl into C++ types and type supports at build time, and
# idl_reflect adds compile-time field visitors and the stand-alone OMG IDL schema of each type; nothing generated
# is committed. Target vdt::msg.

set(VDT_IDL_FILES
    common.idl
    vehicle_state.idl
    operator_command.idl
    control_setpoint.idl
    link_status.idl
    service_health.idl
    aerodb.idl
    training_progress.idl
    event.idl
    engagement_command.idl)

set(gen_root ${CMAKE_BINARY_DIR}/generated)
set(gen_dir ${gen_root}/vdt/msg)
file(MAKE_DIRECTORY ${gen_dir})

set(idl_paths "")
set(dds_sources "")
set(reflect_headers "")
foreach(idl IN LISTS VDT_IDL_FILES)
  get_filename_component(stem ${idl} NAME_WE)
  list(APPEND idl_paths ${CMAKE_CURRENT_SOURCE_DIR}/${idl})
  list(APPEND dds_sources ${gen_dir}/${stem}.cxx ${gen_dir}/${stem}PubSubTypes.cxx)
  list(APPEND dds_headers ${gen_dir}/${stem}.h ${gen_dir}/${stem}PubSubTypes.h)
  list(APPEND reflect_headers ${gen_dir}/${stem}_reflect.hpp)
endforeach()

add_custom_command(
  OUTPUT ${dds_sources} ${dds_headers}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -cs -I ${CMAKE_CURRENT_SOURCE_DIR} -d ${gen_dir} ${idl_paths}
  DEPENDS ${idl_paths}
  COMMENT "fastddsgen: generating message types from idl/"
  VERBATIM)

add_executable(idl_reflect tools/idl_reflect.cpp)
vdt_target_defaults(idl_reflect)

add_custom_command(
  OUTPUT ${reflect_headers} ${gen_dir}/idl_schemas.cpp
  COMMAND idl_reflect ${gen_dir} ${idl_paths}
  DEPENDS idl_reflect ${idl_paths}
  COMMENT "idl_reflect: generating field visitors and schemas from idl/"
  VERBATIM)

add_library(vdt_msg ${dds_sources} ${gen_dir}/idl_schemas.cpp)
add_library(vdt::msg ALIAS vdt_msg)
target_sources(vdt_msg PRIVATE ${reflect_headers})
# The generated code is not ours to clean up: build it with the compiler's defaults, not the project's warnings.
target_include_directories(vdt_msg PUBLIC ${gen_root} ${gen_dir} ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vdt_msg PUBLIC fastrtps fastcdr nlohmann_json::nlohmann_json)
target_compile_features(vdt_msg PUBLIC cxx_std_20)
set_target_properties(vdt_msg PROPERTIES POSITION_INDEPENDENT_CODE ON)
