# recorder: every topic of the bus to MCAP (see docs/RECORDER.md). Every key is checked at start; an unknown
# key, a bad value or a topic pattern that selects nothing stops the start with file, line, key and reason.
recorder:
  output_dir: /var/lib/vdt/recordings
  # {date} {time} (UTC), {host}, {domain}, {pid}; ".mcap" is added (or _0001.mcap, ... when split).
  file_name: "vdt_{host}_{date}_{time}"
  include: ["*"]           # shell patterns on topic names: * ? [abc] [a-z] [!x]
  exclude: []
  compression: zstd        # zstd | lz4 | none
  compression_level: 1     # zstd 1..19, lz4 0..12
  chunk_size_bytes: 1048576
  chunk_duration_s: 1.0    # a crash (kill -9) loses at most this much of the latest data
  split:
    max_bytes: 0           # 0 = no split by size; else at least 65536
    max_duration_s: 0      # 0 = no split by duration; else at least 1
  queue_capacity: 65536    # samples between the DDS threads and the writer thread; overflow is counted
  reader_max_samples: 65536  # each DDS reader keeps all samples, up to this many unread per vehicle (256 .. 1e7)
  sync: none               # none (survives kill -9) | fdatasync (survives power loss, slower)
