# One host, one object: `o2ca2 launch examples/counter/counter.yaml` (from the repository root).
# The launcher starts the host's Zenoh router, a name server and the counter in its own process.
system:
  name: counter
hosts:
  laptop:
    local_port: 7500           # the router listens on tcp/127.0.0.1:7500
    objects:
      - name: counter
        class: examples.counter.counter_object:Counter
        parameters: {limit: 100}
