// Status flags of one control frame.
#pragma once

namespace rstep {

/// How a frame went. Values combine as bit flags; 0 is a normal frame.
enum FrameStatus : unsigned {
  kFrameOk = 0,
  /// The measurement was not finite: the frame ran open loop (e = 0), as it does without a
  /// measurement (a null measurement is open loop by choice and not flagged).
  kMeasurementRejected = 1u << 0,
  /// Fewer than N future reference samples were buffered: the frame did not run, the state is
  /// unchanged (push samples until previewReady()).
  kPreviewIncomplete = 1u << 1,
  /// The step timeline given to the step modifier was not ordered by begin_frame or repeated
  /// an id among the kmax steps it considers: no modification was decided this frame.
  kBadTimeline = 1u << 2,
  /// The observer error was not finite: no modification was decided this frame.
  kBadError = 1u << 3,
};

}  // namespace rstep
