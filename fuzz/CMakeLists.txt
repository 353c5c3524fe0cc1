# libFuzzer targets (configure with -DREEBSHAPE_FUZZ=ON and clang; see run.sh). The top level
# compiles everything with -fsanitize=fuzzer-no-link,address,undefined; the targets link libFuzzer.
foreach(target IN ITEMS off obj ply stl elements landmarks roundtrip)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_compile_options(fuzz_${target} PRIVATE ${REEBSHAPE_WARNINGS})
  target_link_libraries(fuzz_${target} PRIVATE reebshape::io)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# Small degenerate meshes through the whole pipeline (field -> Reeb graph -> skeleton -> segmentation).
add_executable(fuzz_pipeline fuzz_pipeline.cpp)
target_compile_options(fuzz_pipeline PRIVATE ${REEBSHAPE_WARNINGS})
target_link_libraries(fuzz_pipeline PRIVATE reebshape::pipeline reebshape::retrieval)
target_link_options(fuzz_pipeline PRIVATE -fsanitize=fuzzer)
# The shape library's blob decoders (seeds: blobs of real signatures, from `sqlite3 lib.db
# "SELECT writefile(id || '.blob', blob) FROM signatures"`, and a few broken ones).
add_executable(fuzz_signature_blob fuzz_signature_blob.cpp)
target_compile_options(fuzz_signature_blob PRIVATE ${REEBSHAPE_WARNINGS})
target_link_libraries(fuzz_signature_blob PRIVATE reebshape::index)
target_link_options(fuzz_signature_blob PRIVATE -fsanitize=fuzzer)
