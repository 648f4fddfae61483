# SPDX-License-Identifier: MIT
# The GoogleTest cases of io_camera_test that need a real V4L2 device: skipped on the host, run in
# the camera VM against the vivid driver's /dev/video0 (hil_tests/vm/vm_camera.sh), each
# registered as a `vm` ctest entry by hil_tests/vm/CMakeLists.txt.
set(IO_CAMERA_VM_CASES
  CameraV4l2.DriverStampsOnTheMonotonicClockAtTheOfferedRate
  CameraV4l2.StampAfterDeliveryFallsBackToGrabTimeMinusLatency
  CameraV4l2.ManualExposureAcceptedOrRejectedByTheDevice
  CameraV4l2.BadDeviceUnsupportedSizeAndRateGiveTheirErrors
  CameraV4l2.UnpluggedWhileStreamingGivesGrabFailed)
