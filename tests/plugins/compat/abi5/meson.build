# The metric test plugin (geometry and poses) and the shipped corridor example as they were at
# ABI 5 (README), against today's headers. tests/test_sdk.sh also builds the corridor-world/
# folder, verbatim as shipped, from a staged install with pkg-config alone.
compat_plugins += shared_module('metric', 'metric_plugin.cpp', kwargs : compat_source_kwargs)
compat_plugins += shared_module('corridor', 'corridor-world/corridor.cpp', kwargs : compat_source_kwargs)
