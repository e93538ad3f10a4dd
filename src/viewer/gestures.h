// Mouse gestures of the viewer: which drag a button press starts, when a press turns into
// a drag (after kDragThreshold pixels, so that a click with a shaky hand stays a click),
// and which release is a click. Left: orbit, or, pressed on the selected object, move it
// (Shift: rotate, Ctrl: scale); middle: pan; right: look around (and fly with WASD/QE).
// One gesture at a time: buttons pressed during a gesture are ignored until it ends.
// Button and modifier numbers are GLFW's.
#pragma once
#include "core/math.h"

namespace ot::viewer {

enum class Drag { None, Orbit, Pan, Look, Move, Rotate, Scale };

inline constexpr int kButtonLeft = 0, kButtonRight = 1, kButtonMiddle = 2;
inline constexpr int kModShift = 1, kModControl = 2;
inline constexpr float kDragThreshold = 3.0f;  // pixels

struct DragStep {
  Drag mode = Drag::None;  // None: nothing to apply
  vec2 delta{0.0f};        // since the previous step
  vec2 total{0.0f};        // since the press
  vec2 position{0.0f};     // the cursor now
};

class Gestures {
public:
  // A button went down at `position`; on_selected: the press hit the selected object.
  void press(int button, int mods, vec2 position, bool on_selected);
  // The cursor moved.
  DragStep move(vec2 position);
  // A button went up; true when that ends a left click (a press that never dragged).
  bool release(int button);

  bool active() const { return button_ >= 0; }
  bool dragging() const { return dragging_; }
  int button() const { return button_; }
  Drag mode() const { return mode_; }  // what the gesture does once it drags
  vec2 press_position() const { return press_; }

private:
  int button_ = -1;
  Drag mode_ = Drag::None;
  bool dragging_ = false;
  vec2 press_{0.0f};
  vec2 last_{0.0f};
};

}  // namespace ot::viewer
