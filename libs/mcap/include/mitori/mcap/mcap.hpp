// mitori::mcap: writing, reading and recovering MCAP files (https://mcap.dev/spec). Pure C++,
// no DDS: the recorder and `mitori bag` sit on top of it.
#pragma once

#include "mitori/mcap/reader.hpp"
#include "mitori/mcap/recover.hpp"
#include "mitori/mcap/types.hpp"
#include "mitori/mcap/writer.hpp"
