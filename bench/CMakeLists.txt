# Benchmarks print figures; they are never part of the test pass/fail.
add_executable(mitori-bench-transport transport_bench.cpp)
target_link_libraries(mitori-bench-transport PRIVATE mitori::mesh CLI11::CLI11)
mitori_target_defaults(mitori-bench-transport)

# The control path hand -> executor -> arm, one process per role, with the executor's and the
# arm's real cores (bench/control_path_vs_ddsperf.sh runs it).
add_executable(mitori-bench-control-path control_path_bench.cpp)
target_link_libraries(mitori-bench-control-path PRIVATE
  mitori::mesh mitori::executor_core mitori::arm_core mitori::bridge mitori::robot CLI11::CLI11)
mitori_target_defaults(mitori-bench-control-path)

add_executable(mitori-bench-contact contact_bench.cpp)
target_link_libraries(mitori-bench-contact PRIVATE mitori::contact)
mitori_target_defaults(mitori-bench-contact)
target_compile_definitions(mitori-bench-contact PRIVATE MITORI_MODELS_DIR="${PROJECT_SOURCE_DIR}/models/square_peg")

add_executable(mitori-bench-observation observation_bench.cpp)
target_link_libraries(mitori-bench-observation PRIVATE mitori::observation mitori::runtime CLI11::CLI11)
mitori_target_defaults(mitori-bench-observation)

# PCL's stock ICP as a baseline next to perception's matcher. PCL's headers only in this file.
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search registration)
add_executable(mitori-bench-pcl-baseline pcl_baseline_bench.cpp)
target_include_directories(mitori-bench-pcl-baseline SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(mitori-bench-pcl-baseline PRIVATE mitori::observation CLI11::CLI11 pcl_common pcl_kdtree pcl_search)
mitori_target_defaults(mitori-bench-pcl-baseline)
target_compile_definitions(mitori-bench-pcl-baseline PRIVATE MITORI_MODELS_DIR="${PROJECT_SOURCE_DIR}/models/square_peg")
target_link_libraries(mitori-bench-transport PRIVATE mitori::version)
target_link_libraries(mitori-bench-observation PRIVATE mitori::version)
target_link_libraries(mitori-bench-pcl-baseline PRIVATE mitori::version)
target_link_libraries(mitori-bench-control-path PRIVATE mitori::version)
target_link_libraries(mitori-bench-contact PRIVATE mitori::version CLI11::CLI11)
