# faults: the fault tools as a library (network namespaces and a bridge, iptables partition and loss, process
# freeze/kill/restart, per-process clock jumps). No DDS: used by `vdt fault`, the launcher and the tests.
vdt_add_library(vdt_faults
  SOURCES src/command.cpp src/netns.cpp src/packet_filter.cpp src/process.cpp src/fake_clock.cpp)
