# Tests that start real processes on a real DDS bus and real UDP sockets.
