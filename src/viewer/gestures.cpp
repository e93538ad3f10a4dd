#include "viewer/gestures.h"

namespace ot::viewer {

void Gestures::press(int button, int mods, vec2 position, bool on_selected) {
  if (active()) return;
  if (button == kButtonLeft) {
    mode_ = !on_selected           ? Drag::Orbit
            : (mods & kModShift)   ? Drag::Rotate
            : (mods & kModControl) ? Drag::Scale
                                   : Drag::Move;
  } else if (button == kButtonMiddle) {
    mode_ = Drag::Pan;
  } else if (button == kButtonRight) {
    mode_ = Drag::Look;
  } else {
    return;
  }
  button_ = button;
  dragging_ = false;
  press_ = last_ = position;
}

DragStep Gestures::move(vec2 position) {
  DragStep step;
  if (!active()) return step;
  if (!dragging_ && glm::length(position - press_) <= kDragThreshold) return step;
  dragging_ = true;
  step.mode = mode_;
  step.delta = position - last_;
  step.total = position - press_;
  step.position = position;
  last_ = position;
  return step;
}

bool Gestures::release(int button) {
  if (button != button_) return false;
  const bool click = button == kButtonLeft && !dragging_;
  button_ = -1;
  mode_ = Drag::None;
  dragging_ = false;
  return click;
}

}  // namespace ot::viewer
