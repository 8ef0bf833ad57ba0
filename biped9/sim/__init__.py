"""The closed-loop walk: phase scheduler, impacts, zero-order-hold control, metrics."""
