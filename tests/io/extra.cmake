# tests/io/mcap_writer_test.cpp checks the MCAP writer's CRCs against zlib's crc32, a CRC-32
# the writer does not use (it takes Boost.CRC's).
find_package(ZLIB REQUIRED)
target_link_libraries(test_io PRIVATE ZLIB::ZLIB)
