# Cross-component tests: real DDS over loopback, end-to-end, golden outputs.
