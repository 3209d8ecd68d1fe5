#pragma once

namespace palpate {

/// Direction of a witness function's zero crossing that triggers its event.
enum class CrossingDirection { kRising, kFalling, kEither };

}  // namespace palpate
