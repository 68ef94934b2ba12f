#pragma once
/// @file Umbrella header for ehctl/can: the ECU's side of E2E-protected CAN frames.
#include "ehctl/can/brake_request_fallback.hpp"
#include "ehctl/can/crc8.hpp"
#include "ehctl/can/e2e_receiver.hpp"
