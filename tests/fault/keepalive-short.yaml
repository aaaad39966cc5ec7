# shuttled with short keepalive periods, so an idle-client test is quick.
keepalive: {time_ms: 1000, timeout_ms: 1000}
