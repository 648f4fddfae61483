# SPDX-License-Identifier: MIT
# hil_tests/vm: SocketCAN tests in a QEMU VM (Debian's generic kernel + vcan), since the build
# host's kernel may have no CAN. One boot runs the whole batch (fixture test `vm_boot`); each case
# is then its own ctest entry (label `vm`) that reads its result from the boot's console log.
# Only the boot is skipped (exit 77) and only when qemu cannot start.
# A second boot, `vm_camera_boot`, runs the camera cases against the vivid V4L2 driver (below).

# One boot (fixture test NAME, resource lock airdock_vm: never two VMs at once) and a ctest entry
# per case, read from the boot's console log.
function(airdock_vm_boot name fixture out_dir test_timeout)
  cmake_parse_arguments(B "" "" "CASES;RUN_ARGS" ${ARGN})
  add_test(NAME ${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm_run.sh --out ${out_dir} ${B_RUN_ARGS})
  set_tests_properties(${name} PROPERTIES LABELS vm TIMEOUT ${test_timeout} SKIP_RETURN_CODE 77
                       FIXTURES_SETUP ${fixture} RESOURCE_LOCK airdock_vm)
  foreach(c IN LISTS B_CASES)
    add_test(NAME vm.${c} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm_case.sh ${out_dir}/console.log ${c})
    set_tests_properties(vm.${c} PROPERTIES LABELS vm TIMEOUT 10 SKIP_RETURN_CODE 77
                         FIXTURES_REQUIRED ${fixture})
  endforeach()
endfunction()

# The camera VM: its own boot, so the CAN boot neither loads the video modules nor carries the
# camera programs' libraries (40 MB of initramfs since the capture is V4L2 + libjpeg-turbo; 292 MB
# with OpenCV videoio before). io_camera_test's CameraV4l2.* cases against vivid's /dev/video0,
# and dock_onboard with camera.source v4l2 (when it is built with V4L2) against fake_autopilot.
if(TARGET io_camera_test)
  set(cam_dir ${CMAKE_CURRENT_BINARY_DIR}/run-camera)
  set(cam_args --bin $<TARGET_FILE:io_camera_test>)
  include(${CMAKE_SOURCE_DIR}/onboard/io/test/vm_cases.cmake)
  set(cam_cases ${IO_CAMERA_VM_CASES})
  set(onboard_v4l2 OFF)
  if(TARGET dock_onboard AND TARGET fake_autopilot)
    get_target_property(defs dock_onboard COMPILE_DEFINITIONS)
    if(defs MATCHES "AIRDOCK_APP_V4L2")
      set(onboard_v4l2 ON)
    endif()
  endif()
  if(onboard_v4l2)
    # Presses vivid's Disconnect while dock_onboard streams (no v4l2-ctl in the VM).
    add_executable(v4l2_press v4l2_press.cpp)
    airdock_warnings(v4l2_press)
    list(APPEND cam_args --bin $<TARGET_FILE:dock_onboard> --bin $<TARGET_FILE:fake_autopilot>
         --bin $<TARGET_FILE:v4l2_press>
         --file ${CMAKE_CURRENT_SOURCE_DIR}/vivid_calibration.yaml=/etc/airdock/vivid_calibration.yaml)
    list(APPEND cam_cases VmCamera.DockOnboardV4l2 VmCamera.DockOnboardV4l2Errors
         VmCamera.DockOnboardV4l2Unplugged)
  else()
    message(STATUS "vm: dock_onboard with V4L2 not built (parts app, perception); the camera VM "
                   "runs io_camera_test only")
  endif()
  # Uncompressed initramfs (gunzip of ~290 MB under TCG is slower than reading it), 2 GB for it
  # and the ASan build's binaries.
  airdock_vm_boot(vm_camera_boot airdock_vm_camera ${cam_dir} 300 CASES ${cam_cases}
                  RUN_ARGS --script ${CMAKE_CURRENT_SOURCE_DIR}/vm_camera.sh --video
                           --compress none --mem 2048 --timeout 240 ${cam_args})
endif()

find_program(AIRDOCK_CANSEND cansend)
find_program(AIRDOCK_CANDUMP candump)
if(NOT AIRDOCK_CANSEND OR NOT AIRDOCK_CANDUMP)
  message(WARNING "vm: can-utils (cansend, candump) not found; the vm tests need them (apt-get install can-utils)")
  return()
endif()

set(run_dir ${CMAKE_CURRENT_BINARY_DIR}/run)
set(bins ${AIRDOCK_CANSEND} ${AIRDOCK_CANDUMP})
# The VM cases (GoogleTest names, or AIRDOCK_CASE names printed by vm_batch.sh).
set(cases VmSmoke.CansendCandump)
if(TARGET gatelink_vm_tests AND TARGET dock_gate_emulator)
  list(APPEND bins $<TARGET_FILE:gatelink_vm_tests> $<TARGET_FILE:dock_gate_emulator>)
  if(TARGET dock_gate)
    list(APPEND bins $<TARGET_FILE:dock_gate>)
    list(APPEND cases VmCli.DockGateStatusOverVcan)
  endif()
  include(${CMAKE_SOURCE_DIR}/onboard/gatelink/test/vm_cases.cmake OPTIONAL RESULT_VARIABLE have_cases)
  if(have_cases)
    list(APPEND cases ${GATELINK_VM_CASES})
  endif()
else()
  message(STATUS "vm: gatelink_vm_tests or dock_gate_emulator not built; only the VM smoke case runs")
endif()

set(bin_args "")
foreach(b IN LISTS bins)
  list(APPEND bin_args --bin ${b})
endforeach()
airdock_vm_boot(vm_boot airdock_vm ${run_dir} 150 CASES ${cases}
                RUN_ARGS --script ${CMAKE_CURRENT_SOURCE_DIR}/vm_batch.sh --timeout 100 ${bin_args})
