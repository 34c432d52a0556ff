# Every test executable runs as one CTest test on a DDS domain of its own, with the loopback
# Cyclone config, so `ctest -j2` never lets two tests see each other and nothing leaves lo.
find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

set(MITORI_TEST_CYCLONE_CONFIG "${PROJECT_SOURCE_DIR}/deploy/cyclone/loopback.xml")
# Two build trees testing on one machine at once would share these domains and see each
# other's processes: give the second tree another range (-DMITORI_TEST_FIRST_DOMAIN=120).
set(MITORI_TEST_FIRST_DOMAIN 11 CACHE STRING "DDS domain of the first test; the others follow, one each")
if(NOT MITORI_TEST_FIRST_DOMAIN MATCHES "^[0-9]+$" OR MITORI_TEST_FIRST_DOMAIN GREATER 170)
  message(FATAL_ERROR "MITORI_TEST_FIRST_DOMAIN = '${MITORI_TEST_FIRST_DOMAIN}': must be a number from 0 to 170 "
                      "(Cyclone's domains end at 232, and the tests take about 60)")
endif()
set(MITORI_NEXT_TEST_DOMAIN ${MITORI_TEST_FIRST_DOMAIN} CACHE INTERNAL "")

add_library(mitori_test_support STATIC support/process_group.cpp)
target_include_directories(mitori_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mitori_test_support PUBLIC GTest::gtest GTest::gmock mitori::mesh)
mitori_target_defaults(mitori_test_support)
# GoogleTest and GoogleMock parsed once for every test's files, not once per file.
target_precompile_headers(mitori_test_support PRIVATE <gtest/gtest.h> <gmock/gmock.h>)

# mitori_add_test(<name> LABEL <unit|integration|system> SOURCES ... LIBS ...)
function(mitori_add_test name)
  cmake_parse_arguments(ARG "" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE mitori_test_support GTest::gtest_main ${ARG_LIBS})
  mitori_target_defaults(${name})
  target_precompile_headers(${name} REUSE_FROM mitori_test_support)
  # With the header precompiled, GCC 12 reports its known false -Warray-bounds and
  # -Wstringop-overflow on std::string concatenation inlined into test bodies (GCC bugs 105329
  # and 105651); the libraries and programs under test keep both.
  target_compile_options(${name} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds -Wno-stringop-overflow>)
  add_test(NAME ${name} COMMAND ${name} --gtest_color=no)
  set(domain ${MITORI_NEXT_TEST_DOMAIN})
  math(EXPR next "${domain} + 1")
  set(MITORI_NEXT_TEST_DOMAIN ${next} CACHE INTERNAL "")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  set_tests_properties(${name} PROPERTIES
    LABELS ${ARG_LABEL}
    TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "MITORI_TEST_DOMAIN=${domain};CYCLONEDDS_URI=file://${MITORI_TEST_CYCLONE_CONFIG};MITORI_QOS_DIR=${PROJECT_SOURCE_DIR}/qos")
endfunction()

mitori_add_test(qos_unit_test LABEL unit
  SOURCES unit/qos_profiles_test.cpp unit/catalogue_test.cpp
  LIBS mitori::qos mitori::idl)
mitori_add_test(runtime_unit_test LABEL unit
  SOURCES unit/config_map_test.cpp unit/stream_meter_test.cpp unit/synthetic_scene_test.cpp
  LIBS mitori::runtime mitori::frame_monitor_core mitori::frame_source_core)
mitori_add_test(contact_unit_test LABEL unit
  SOURCES unit/contact_tables_test.cpp unit/cone_test.cpp unit/analyze_cli_test.cpp
          unit/polyhedron_detection_test.cpp unit/transitions_test.cpp unit/solid_test.cpp
  LIBS mitori::contact mitori_cli)
target_compile_definitions(contact_unit_test PRIVATE MITORI_MODELS_DIR="${PROJECT_SOURCE_DIR}/models/square_peg")
# The part-pair generator and its catalogue; the committed models/ are what it writes.
mitori_add_test(parts_unit_test LABEL unit
  SOURCES unit/parts_test.cpp
  LIBS mitori::parts mitori_parts_cli)
target_compile_definitions(parts_unit_test PRIVATE MITORI_MODELS_ROOT="${PROJECT_SOURCE_DIR}/models")
add_test(NAME parts_catalogue_check_test
  COMMAND $<TARGET_FILE:mitori-parts> catalogue --check --out ${PROJECT_SOURCE_DIR}/models)
set_tests_properties(parts_catalogue_check_test PROPERTIES LABELS unit TIMEOUT 60)
mitori_add_test(mcap_unit_test LABEL unit
  SOURCES unit/mcap_roundtrip_test.cpp unit/mcap_damage_test.cpp unit/mcap_bag_cli_test.cpp
  LIBS mitori::mcap mitori_cli)
mitori_add_test(dyntype_unit_test LABEL unit
  SOURCES unit/dyntype_model_test.cpp unit/dyntype_idl_test.cpp unit/dyntype_decode_test.cpp
          unit/dyntype_encode_test.cpp unit/dyntype_robustness_test.cpp
  LIBS mitori::dyntype)
mitori_add_test(mesh_integration_test LABEL integration
  SOURCES integration/qos_readback_test.cpp integration/status_events_test.cpp integration/discovery_test.cpp
          integration/raw_keys_test.cpp
  LIBS mitori::mesh)
# The observation pipeline offline against truth, twenty demonstrations (about 2 minutes).
mitori_add_test(observation_scoring_test LABEL integration TIMEOUT 600
  SOURCES integration/observation_scoring_test.cpp
  LIBS mitori::observation)
target_compile_definitions(observation_scoring_test PRIVATE MITORI_MODELS_DIR="${PROJECT_SOURCE_DIR}/models/square_peg")

# The execution experiment offline: the plan under random initial errors against the
# position-only replay, in the simulated cell (a few seconds).
mitori_add_test(execution_offline_test LABEL integration TIMEOUT 300
  SOURCES integration/execution_offline_test.cpp
  LIBS mitori::execution mitori::observation)
target_compile_definitions(execution_offline_test PRIVATE MITORI_MODELS_DIR="${PROJECT_SOURCE_DIR}/models/square_peg")

mitori_add_test(types_integration_test LABEL integration
  SOURCES integration/types_roundtrip_test.cpp
  LIBS mitori::mesh)
mitori_add_test(service_system_test LABEL system TIMEOUT 180
  SOURCES system/service_mesh_test.cpp
  LIBS mitori::mesh)
target_compile_definitions(service_system_test PRIVATE
  MITORI_FRAME_SOURCE_BIN="$<TARGET_FILE:mitori-frame-source>"
  MITORI_FRAME_MONITOR_BIN="$<TARGET_FILE:mitori-frame-monitor>"
  MITORI_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/system-logs")
add_dependencies(service_system_test mitori-frame-source mitori-frame-monitor)

# A service process under a Type=notify unit, the test in systemd's place: readiness, the
# watchdog fed from the service's loop, stopping.
mitori_add_test(systemd_notify_system_test LABEL system TIMEOUT 120
  SOURCES system/systemd_notify_test.cpp
  LIBS mitori::mesh)
target_compile_definitions(systemd_notify_system_test PRIVATE
  MITORI_FRAME_MONITOR_BIN="$<TARGET_FILE:mitori-frame-monitor>")
add_dependencies(systemd_notify_system_test mitori-frame-monitor)
# Every host's units of deploy/lab.yaml pass `systemd-analyze verify`, run from the build's bin/
# (skipped, saying so, without systemd-analyze).
add_test(NAME systemd_units_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/systemd_units_test.sh $<TARGET_FILE:mitori> ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR}/deploy/lab.yaml)
set_tests_properties(systemd_units_test PROPERTIES LABELS unit TIMEOUT 120 SKIP_RETURN_CODE 77)

# The installed tree, moved elsewhere, still works (and the CMake package builds a consumer).
set(relocation_domain ${MITORI_NEXT_TEST_DOMAIN})
math(EXPR next "${relocation_domain} + 1")
set(MITORI_NEXT_TEST_DOMAIN ${next} CACHE INTERNAL "")
add_test(NAME install_relocation_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/install_relocation_test.sh ${PROJECT_BINARY_DIR} ${relocation_domain})
set_tests_properties(install_relocation_test PROPERTIES LABELS system TIMEOUT 300
  ENVIRONMENT "CYCLONEDDS_URI=file://${MITORI_TEST_CYCLONE_CONFIG}")

# The control-path benchmark's roles together for two seconds: the arm applies the setpoints.
set(control_smoke_domain ${MITORI_NEXT_TEST_DOMAIN})
math(EXPR next "${control_smoke_domain} + 1")
set(MITORI_NEXT_TEST_DOMAIN ${next} CACHE INTERNAL "")
add_test(NAME control_path_bench_smoke_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench/control_path_smoke_test.sh $<TARGET_FILE:mitori-bench-control-path>
          ${control_smoke_domain})
set_tests_properties(control_path_bench_smoke_test PROPERTIES LABELS integration TIMEOUT 60
  ENVIRONMENT "CYCLONEDDS_URI=file://${MITORI_TEST_CYCLONE_CONFIG};MITORI_QOS_DIR=${PROJECT_SOURCE_DIR}/qos")

# Every program answers --version (after they are all built: the test runs what bin/ holds).
add_test(NAME version_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/version_test.sh ${CMAKE_BINARY_DIR}/bin
         ${PROJECT_VERSION})
set_tests_properties(version_test PROPERTIES LABELS unit TIMEOUT 60)

# The bash completion as a shell calls it, a topic name from a live publisher included.
set(completion_domain ${MITORI_NEXT_TEST_DOMAIN})
math(EXPR next "${completion_domain} + 1")
set(MITORI_NEXT_TEST_DOMAIN ${next} CACHE INTERNAL "")
add_test(NAME completion_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/completion_test.sh ${PROJECT_SOURCE_DIR}
         $<TARGET_FILE:mitori> ${completion_domain})
set_tests_properties(completion_test PROPERTIES LABELS system TIMEOUT 60 SKIP_RETURN_CODE 77
  ENVIRONMENT "CYCLONEDDS_URI=file://${MITORI_TEST_CYCLONE_CONFIG};MITORI_QOS_DIR=${PROJECT_SOURCE_DIR}/qos")

add_test(NAME layering_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lint/layering_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layering_test PROPERTIES LABELS unit TIMEOUT 30)
add_test(NAME format_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lint/format_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(format_test PROPERTIES LABELS unit TIMEOUT 120 SKIP_RETURN_CODE 77)

mitori_add_test(tools_system_test LABEL system TIMEOUT 240
  SOURCES system/tools_test.cpp
  LIBS mitori::mesh mitori::mcap nlohmann_json::nlohmann_json)
target_compile_definitions(tools_system_test PRIVATE
  MITORI_CLI_BIN="$<TARGET_FILE:mitori>"
  MITORI_FRAME_SOURCE_BIN="$<TARGET_FILE:mitori-frame-source>"
  MITORI_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/system-logs")
add_dependencies(tools_system_test mitori mitori-frame-source)
# mitori outcome's verdicts against samples published in the same process.
mitori_add_test(outcome_integration_test LABEL integration
  SOURCES integration/outcome_cli_test.cpp
  LIBS mitori_cli)
mitori_add_test(tools_unit_test LABEL unit
  SOURCES unit/tools_unit_test.cpp
  LIBS mitori_cli)
# Every policy of the QoS table from YAML through DDS and a recording's metadata to the replayed writer.
mitori_add_test(qos_roundtrip_integration_test LABEL integration
  SOURCES integration/qos_roundtrip_test.cpp
  LIBS mitori_cli)

# Files mitori records are read by the MCAP reference reader for JavaScript (@mcap/core from
# the npm registry) with CRCs checked, and Foxglove decodes exactly what was published.
set(mcap_js_domain ${MITORI_NEXT_TEST_DOMAIN})
math(EXPR next "${mcap_js_domain} + 1")
set(MITORI_NEXT_TEST_DOMAIN ${next} CACHE INTERNAL "")
add_test(NAME mcap_js_interop_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interop/mcap_js_test.sh ${PROJECT_BINARY_DIR} ${mcap_js_domain})
set_tests_properties(mcap_js_interop_test PROPERTIES LABELS "system;interop" TIMEOUT 300 SKIP_RETURN_CODE 77
  ENVIRONMENT "CYCLONEDDS_URI=file://${MITORI_TEST_CYCLONE_CONFIG};MITORI_QOS_DIR=${PROJECT_SOURCE_DIR}/qos")

mitori_add_test(deploy_unit_test LABEL unit
  SOURCES unit/deploy_test.cpp unit/deploy_errors_test.cpp unit/deploy_generate_test.cpp unit/deploy_graph_test.cpp
  LIBS mitori::deploy mitori::qos)
target_compile_definitions(deploy_unit_test PRIVATE
  MITORI_DEPLOY_README="${PROJECT_SOURCE_DIR}/deploy/README.md" MITORI_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")

mitori_add_test(launch_system_test LABEL system TIMEOUT 180
  SOURCES system/launch_test.cpp
  LIBS mitori::mesh)
target_compile_definitions(launch_system_test PRIVATE MITORI_CLI_BIN="$<TARGET_FILE:mitori>"
  MITORI_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
add_dependencies(launch_system_test mitori mitori-frame-source mitori-frame-monitor mitori-arm mitori-executor)

# Hosts in network namespaces (needs root; reported as skipped where namespaces cannot be made).
mitori_add_test(multihost_system_test LABEL system TIMEOUT 240
  SOURCES system/multihost_test.cpp
  LIBS mitori::mesh nlohmann_json::nlohmann_json)
target_compile_definitions(multihost_system_test PRIVATE MITORI_CLI_BIN="$<TARGET_FILE:mitori>")
add_dependencies(multihost_system_test mitori mitori-frame-source mitori-frame-monitor)
set_tests_properties(multihost_system_test PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")

mitori_add_test(task_recognition_unit_test LABEL unit
  SOURCES unit/pose_correction_test.cpp unit/transition_filter_test.cpp unit/recognizer_test.cpp unit/task_recognition_session_test.cpp
  LIBS mitori::task_recognition_core)
target_compile_definitions(task_recognition_unit_test PRIVATE MITORI_MODELS_DIR="${PROJECT_SOURCE_DIR}/models/square_peg")
mitori_add_test(depth_camera_unit_test LABEL unit
  SOURCES unit/depth_camera_test.cpp unit/depth_camera_noise_test.cpp
  LIBS mitori::depth_camera_core)
target_compile_definitions(depth_camera_unit_test PRIVATE MITORI_MODELS_DIR="${PROJECT_SOURCE_DIR}/models/square_peg")
# The lab cell's shared files: the camera calibration and the cell geometry.
mitori_add_test(cell_unit_test LABEL unit
  SOURCES unit/cell_test.cpp
  LIBS mitori::cell)
# Playback of recorded images: OpenCV writes the test's PNGs (a target of its own, so the
# renderer's tests do not pay for OpenCV).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
mitori_add_test(depth_camera_folder_unit_test LABEL unit
  SOURCES unit/depth_camera_folder_test.cpp
  LIBS mitori::depth_camera_folder opencv_core opencv_imgcodecs)
# The service playing such a folder, as a process.
mitori_add_test(depth_camera_folder_system_test LABEL system TIMEOUT 120
  SOURCES system/depth_camera_folder_test.cpp
  LIBS mitori::mesh opencv_core opencv_imgcodecs)
target_compile_definitions(depth_camera_folder_system_test PRIVATE
  MITORI_DEPTH_CAMERA_BIN="$<TARGET_FILE:mitori-depth-camera>")
add_dependencies(depth_camera_folder_system_test mitori-depth-camera)

mitori_add_test(perception_unit_test LABEL unit
  SOURCES unit/surface_matcher_test.cpp unit/segmentation_test.cpp unit/point_clusters_test.cpp
    unit/worker_pool_test.cpp
  LIBS mitori::perception_core)
target_compile_definitions(perception_unit_test PRIVATE MITORI_MODELS_DIR="${PROJECT_SOURCE_DIR}/models/square_peg")

mitori_add_test(robot_unit_test LABEL unit
  SOURCES unit/robot_test.cpp unit/arm_controller_test.cpp unit/hand_test.cpp unit/driver_session_test.cpp
  LIBS mitori::robot mitori::arm_core mitori::hand_core)
mitori_add_test(planner_unit_test LABEL unit
  SOURCES unit/planner_test.cpp unit/skill_runner_test.cpp unit/bridge_test.cpp unit/skill_conditions_test.cpp unit/executor_session_test.cpp unit/planner_session_test.cpp
  LIBS mitori::planner_core mitori::executor_core mitori::bridge mitori::skill)
target_compile_definitions(planner_unit_test PRIVATE MITORI_MODELS_DIR="${PROJECT_SOURCE_DIR}/models/square_peg")
mitori_add_test(world_unit_test LABEL unit
  SOURCES unit/world_test.cpp unit/contact_physics_test.cpp unit/cell_simulation_test.cpp
  LIBS mitori::world_core)
target_compile_definitions(world_unit_test PRIVATE MITORI_MODELS_DIR="${PROJECT_SOURCE_DIR}/models/square_peg")

# The arm's safety as processes: a killed commander, bad setpoint streams, exclusive ownership.
add_executable(mitori-test-arm-commander support/arm_commander.cpp)
target_link_libraries(mitori-test-arm-commander PRIVATE mitori::mesh mitori::robot)
mitori_target_defaults(mitori-test-arm-commander)
mitori_add_test(arm_faults_system_test LABEL system TIMEOUT 120
  SOURCES system/arm_faults_test.cpp
  LIBS mitori::mesh mitori::robot)
target_compile_definitions(arm_faults_system_test PRIVATE MITORI_ARM_BIN="$<TARGET_FILE:mitori-arm>"
  MITORI_ARM_COMMANDER_BIN="$<TARGET_FILE:mitori-test-arm-commander>")
add_dependencies(arm_faults_system_test mitori-arm mitori-test-arm-commander)

# The executor and the arm as processes: either killed while a sub-skill runs.
mitori_add_test(executor_faults_system_test LABEL system TIMEOUT 120
  SOURCES system/executor_faults_test.cpp
  LIBS mitori::mesh)
target_compile_definitions(executor_faults_system_test PRIVATE MITORI_ARM_BIN="$<TARGET_FILE:mitori-arm>"
  MITORI_EXECUTOR_BIN="$<TARGET_FILE:mitori-executor>" MITORI_DEPLOY_CONFIG_DIR="${PROJECT_SOURCE_DIR}/deploy/config")
add_dependencies(executor_faults_system_test mitori-arm mitori-executor)

# The observation services as processes (world, depth camera, perception, task recognition).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
mitori_add_test(observation_system_test LABEL system TIMEOUT 180
  SOURCES system/observation_test.cpp
  LIBS mitori::mesh mitori::observation mitori::bridge Eigen3::Eigen)
target_compile_definitions(observation_system_test PRIVATE MITORI_CLI_BIN="$<TARGET_FILE:mitori>"
  MITORI_MODELS_DIR="${PROJECT_SOURCE_DIR}/models/square_peg")
add_dependencies(observation_system_test mitori mitori-world mitori-depth-camera mitori-perception mitori-task-recognition)
# Four services keep up with 15 fps on this machine's two cores only when nothing else runs:
# with another test beside it perception drops frames, and the undisturbed run's task model,
# which must be the truth's, loses states. Both cores, then.
set_tests_properties(observation_system_test PROPERTIES PROCESSORS 2)
# Bad input to perception and task recognition (frames, poses, model files), each service a
# process: rejected, counted on health, logged, and the service runs on.
mitori_add_test(observation_bad_input_system_test LABEL system TIMEOUT 120
  SOURCES system/observation_bad_input_test.cpp
  LIBS mitori::mesh mitori::bridge Eigen3::Eigen)
target_compile_definitions(observation_bad_input_system_test PRIVATE
  MITORI_PERCEPTION_BIN="$<TARGET_FILE:mitori-perception>"
  MITORI_TASK_RECOGNITION_BIN="$<TARGET_FILE:mitori-task-recognition>"
  MITORI_MODELS_DIR="${PROJECT_SOURCE_DIR}/models/square_peg")
add_dependencies(observation_bad_input_system_test mitori-perception mitori-task-recognition)

# The README's main job end to end (scripts/main-job.sh): the observation's four services and
# the execution's five, each a process under `mitori launch`. Both cores, as the observation
# system test: perception keeps up with 15 fps only when nothing else runs beside it.
mitori_add_test(end_to_end_system_test LABEL system TIMEOUT 300
  SOURCES system/end_to_end_test.cpp
  LIBS mitori::mesh mitori::mcap)
target_compile_definitions(end_to_end_system_test PRIVATE MITORI_MAIN_JOB="${PROJECT_SOURCE_DIR}/scripts/main-job.sh"
  MITORI_BUILD_DIR="${CMAKE_BINARY_DIR}" MITORI_CLI_BIN="$<TARGET_FILE:mitori>")
add_dependencies(end_to_end_system_test mitori mitori-run-pictures mitori-world mitori-sim-cell mitori-depth-camera mitori-perception
  mitori-task-recognition mitori-planner mitori-executor mitori-arm mitori-hand)
set_tests_properties(end_to_end_system_test PROPERTIES PROCESSORS 2)
