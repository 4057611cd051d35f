# The corridor example as it was at ABI 3 (README), against today's headers.
compat_plugins += shared_module('corridor', 'corridor.cpp', kwargs : compat_source_kwargs)
