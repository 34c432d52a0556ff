# Benchmarks print figures; they are never part of the test pass/fail.
add_executable(mitori-bench-transport transport_bench.cpp)
target_link_libraries(mitori-bench-transport PRIVATE mitori::mesh CLI11::CLI11)
mitori_target_defaults(mitori-bench-transport)

add_executable(mitori-bench-contact contact_bench.cpp)
target_link_libraries(mitori-bench-contact PRIVATE mitori::contact)
mitori_target_defaults(mitori-bench-contact)
target_compile_definitions(mitori-bench-contact PRIVATE MITORI_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")

add_executable(mitori-bench-observation observation_bench.cpp)
target_link_libraries(mitori-bench-observation PRIVATE mitori::observation CLI11::CLI11)
mitori_target_defaults(mitori-bench-observation)
target_compile_definitions(mitori-bench-observation PRIVATE MITORI_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
