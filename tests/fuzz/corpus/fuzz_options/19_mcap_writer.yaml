chunk_size_bytes: 1048576
compression: lz4
zstd_level: 3
profile: ros2
chunk_crc: true
data_section_crc: false
