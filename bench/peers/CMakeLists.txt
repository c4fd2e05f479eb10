# Peer benchmarks: our side of the comparisons scripts/bench_all.sh runs against the
# Rust nmea crate, pynmea2 and FilterPy 2.0.0, on the files make_stream writes.
add_executable(make_stream make_stream.cpp)
target_link_libraries(make_stream PRIVATE usv_fusion::sim usv_fusion_warnings)
foreach(_name bench_peer_decoder bench_peer_ukf)
  add_executable(${_name} ${_name}.cpp)
  target_link_libraries(${_name} PRIVATE usv_fusion::usv_fusion usv_fusion_warnings benchmark::benchmark)
endforeach()
