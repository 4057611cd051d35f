# The counting test plugin as it was at ABI 4 (README; its counters), against today's headers.
compat_plugins += shared_module('counting', 'counting_plugin.cpp', kwargs : compat_source_kwargs)
