"""Networks (paper 2.3): plain data, the node-type registry and the shared evaluator."""
