"""The solver fork server's preload: importing this module warms the engine.

multiprocessing's fork server can only be told which modules to import before it forks
its first child (``set_forkserver_preload``), so this one module does its work at import
time — :func:`jawopt.web.warm.warm` — and nothing else imports it.
"""

from jawopt.web.warm import warm

warm()
