"""Sub-commands of ``reconfig``; each module defines ``register(subparsers)``."""
