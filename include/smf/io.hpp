#pragma once
// io: the base utilities every layer may include: files written whole or not at all, byte order
// and CRC-32, JSON files read with one error wording.
#include "smf/io/atomic_file.hpp"
#include "smf/io/bytes.hpp"
#include "smf/io/read_json.hpp"
