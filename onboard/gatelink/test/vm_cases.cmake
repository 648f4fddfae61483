# SPDX-License-Identifier: MIT
# The GoogleTest cases of gatelink_vm_tests, each registered as a `vm` ctest entry by
# hil_tests/vm/CMakeLists.txt (they all run in one VM boot).
set(GATELINK_VM_CASES
  GateProcess.ArmContactCloseLatch
  GateProcess.ReleaseRefusedThenAccepted
  GateProcess.ReplayedCommandActsOnce
  GateProcess.MalformedFramesRejectedAndCountedOnBothSides
  GateProcess.SilenceDetectedWithinHeartbeatTimeoutOnBothSides
  GateProcess.ClockOffsetWithin1msAcrossGateClockWrap
  GateProcess.ForceScriptFileDrivesContact
  GateProcess.CandumpCaptureDecodesToWhatWasSent
  GateProcess.BusOffErrorFrameReported
  GateProcess.BenchBuildTakesLoadCellSamplesFromTheBus)
