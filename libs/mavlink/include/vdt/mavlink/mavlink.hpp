#pragma once

// Umbrella header of vdt::mavlink.

#include "vdt/mavlink/codec.hpp"
#include "vdt/mavlink/crc.hpp"
#include "vdt/mavlink/definition.hpp"
#include "vdt/mavlink/enums.hpp"
#include "vdt/mavlink/error.hpp"
#include "vdt/mavlink/frame.hpp"
#include "vdt/mavlink/key_file.hpp"
#include "vdt/mavlink/log_frame.hpp"
#include "vdt/mavlink/message_table.hpp"
#include "vdt/mavlink/messages.hpp"
#include "vdt/mavlink/parser.hpp"
#include "vdt/mavlink/px4_commands.hpp"
#include "vdt/mavlink/px4_mode.hpp"
#include "vdt/mavlink/sender.hpp"
#include "vdt/mavlink/serialize.hpp"
#include "vdt/hash/sha256.hpp"
#include "vdt/mavlink/signing.hpp"
#include "vdt/mavlink/verifier.hpp"
