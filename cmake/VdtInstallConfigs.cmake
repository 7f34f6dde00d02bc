# Runs at install time (from VdtInstall.cmake): copies config/ to the installation's etc/vdt and the unit
# templates to lib/systemd/system, with the paths that depend on the prefix written in.
#  - a config's "../build/data/X" (the build tree's generated data) becomes the relative path from the
#    installed config to share/vdt/data/X, so configs find their data inside the installation;
#  - @VDT_PREFIX@, @VDT_BINDIR@, @VDT_ETCDIR@, @VDT_SHAREDIR@ in the units become the installed directories.
set(prefix "${CMAKE_INSTALL_PREFIX}")
if(prefix STREQUAL "/usr")
  set(etc_dir "/etc/vdt")
else()
  set(etc_dir "${prefix}/etc/vdt")
endif()
set(share_dir "${prefix}/${VDT_DATADIR}/vdt")
set(bin_dir "${prefix}/${VDT_BINDIR}")
set(dest "$ENV{DESTDIR}")

file(GLOB_RECURSE configs RELATIVE "${VDT_SOURCE_DIR}/config" "${VDT_SOURCE_DIR}/config/*.yaml"
     "${VDT_SOURCE_DIR}/config/*.launch")
foreach(rel IN LISTS configs)
  set(out "${dest}${etc_dir}/${rel}")
  get_filename_component(out_dir "${out}" DIRECTORY)
  get_filename_component(config_dir "${etc_dir}/${rel}" DIRECTORY)
  file(RELATIVE_PATH data_rel "${config_dir}" "${share_dir}/data")
  file(READ "${VDT_SOURCE_DIR}/config/${rel}" text)
  string(REGEX MATCHALL "/" slashes "${rel}")
  list(LENGTH slashes depth)
  set(up "../")  # from config/<rel> up to the repository root
  while(depth GREATER 0)
    string(APPEND up "../")
    math(EXPR depth "${depth} - 1")
  endwhile()
  string(REPLACE "${up}build/data/" "${data_rel}/" text "${text}")
  string(REPLACE "${up}data/" "${data_rel}/" text "${text}")
  file(MAKE_DIRECTORY "${out_dir}")
  message(STATUS "Installing: ${out}")
  file(WRITE "${out}" "${text}")
endforeach()

file(GLOB units "${VDT_SOURCE_DIR}/deploy/systemd/*.service" "${VDT_SOURCE_DIR}/deploy/systemd/*.target")
foreach(unit IN LISTS units)
  get_filename_component(name "${unit}" NAME)
  set(out "${dest}${prefix}/lib/systemd/system/${name}")
  file(READ "${unit}" text)
  # The markers are spelled with ${at}: this file runs from cmake_install.cmake, where no policy is set, and
  # under CMP0053's old behaviour a literal @VDT_BINDIR@ in a quoted argument is itself expanded to the
  # variable VDT_BINDIR ("bin"), so the marker was never found (the .deb check, deploy/check-deb.sh, caught it).
  set(at "@")
  string(REPLACE "${at}VDT_PREFIX${at}" "${prefix}" text "${text}")
  string(REPLACE "${at}VDT_BINDIR${at}" "${bin_dir}" text "${text}")
  string(REPLACE "${at}VDT_ETCDIR${at}" "${etc_dir}" text "${text}")
  string(REPLACE "${at}VDT_SHAREDIR${at}" "${share_dir}" text "${text}")
  file(MAKE_DIRECTORY "${dest}${prefix}/lib/systemd/system")
  message(STATUS "Installing: ${out}")
  file(WRITE "${out}" "${text}")
endforeach()
