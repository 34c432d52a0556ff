// Everything of the mesh layer in one include.
#pragma once

#include "mitori/mesh/dispatcher.hpp"
#include "mitori/mesh/error.hpp"
#include "mitori/mesh/participant.hpp"
#include "mitori/mesh/qos.hpp"
#include "mitori/mesh/reader.hpp"
#include "mitori/mesh/status.hpp"
#include "mitori/mesh/writer.hpp"
