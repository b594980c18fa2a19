#pragma once
/// \file
/// `artisan serve`: the operator's workspace in a web page (docs/modules/serve.md).
#include "serve/serve_context.h"

namespace artisan::tools::serve {

/// Serves the page and the JSON API until SIGINT or SIGTERM. Prints the
/// address on stdout ("artisan serve: http://HOST:PORT/ ..."), the port
/// chosen by the system when options.port is 0. \throws InputError when it
/// cannot listen or the page's files are missing
int run_server(const ServeOptions& options);

}  // namespace artisan::tools::serve
