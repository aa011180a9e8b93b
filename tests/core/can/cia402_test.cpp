// Tests of core/can/cia402: the drive state in a statusword and the controlword commands.

#include "core/can/cia402.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace cdhm::can {
namespace {

TEST(CanCia402, StateFromStatusword) {
  struct Case {
    std::uint16_t statusword;
    DriveState state;
  };
  const std::vector<Case> cases = {
      {0x0000, DriveState::kNotReadyToSwitchOn},
      {0x0020, DriveState::kNotReadyToSwitchOn},  // bit 5 does not matter here
      {0x0040, DriveState::kSwitchOnDisabled},
      {0x0540, DriveState::kSwitchOnDisabled},  // EPOS2 with remote and target reached
      {0x0021, DriveState::kReadyToSwitchOn},
      {0x0131, DriveState::kReadyToSwitchOn},  // voltage enabled, bit 8
      {0x0023, DriveState::kSwitchedOn},
      {0x0027, DriveState::kOperationEnabled},
      {0x0437, DriveState::kOperationEnabled},  // EPOS2, target reached
      {0x2437, DriveState::kOperationEnabled},  // with the following-error bit
      {0x0007, DriveState::kQuickStopActive},
      {0x0017, DriveState::kQuickStopActive},
      {0x000F, DriveState::kFaultReactionActive},
      {0x001F, DriveState::kFaultReactionActive},
      {0x002F, DriveState::kFaultReactionActive},
      {0x0008, DriveState::kFault},
      {0x0018, DriveState::kFault},
      {0x0028, DriveState::kFault},
      {0x0061, DriveState::kUnknown},  // switch on disabled and ready at once
      {0x0001, DriveState::kUnknown},  // ready, quick stop bit clear
      {0x004F, DriveState::kUnknown},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.statusword);
    EXPECT_EQ(driveState(c.statusword), c.state) << driveStateName(driveState(c.statusword));
  }
}

TEST(CanCia402, OnlyTheStateBitsMatter) {
  for (unsigned word = 0; word <= 0xFFFF; ++word) {
    const auto statusword = static_cast<std::uint16_t>(word);
    ASSERT_EQ(driveState(statusword), driveState(statusword & 0x6F)) << word;
  }
  EXPECT_EQ(driveStateName(DriveState::kOperationEnabled), "operation enabled");
  EXPECT_EQ(driveStateName(DriveState::kSwitchOnDisabled), "switch on disabled");
}

TEST(CanCia402, ControlwordValues) {
  EXPECT_EQ(controlword::kShutdown, 0x06);
  EXPECT_EQ(controlword::kSwitchOn, 0x07);
  EXPECT_EQ(controlword::kEnableOperation, 0x0F);
  EXPECT_EQ(controlword::kDisableVoltage, 0x00);
  EXPECT_EQ(controlword::kQuickStop, 0x02);
  EXPECT_EQ(controlword::kFaultReset, 0x80);
  EXPECT_EQ(statusword::kFault, 0x08);
  EXPECT_EQ(statusword::kTargetReached, 0x400);
}

}  // namespace
}  // namespace cdhm::can
