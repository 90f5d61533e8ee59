# The VCP tree: node latency against internal pipelining and tree arity, both views.
# Where the VCP is the bottleneck (slow nodes, no pipelining) the frame time follows the node
# interval; pipelining a node moves the bottleneck back to the memory.
schema_version: 1
name: vcp
description: VCP node latency (20 ... 320 ns, log) x node pipeline stages x arity, culling on/off
model: ../models/akashi92.yaml
scenes: [standard, ../models/scenes/axis-front.yaml]
design: grid
axes:
  vcp.node_latency_ns: {from: 20, to: 320, steps: 5, scale: log}   # 20, 40, 80, 160, 320
  vcp.node_pipeline_stages: [1, 2, 4, 8]
  vcp.arity: [2, 4]
  rdp.culling: [true, false]
fidelity: analytic
outputs: [timing]
