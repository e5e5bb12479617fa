"""Deployment: describe a system in one file, start it on one machine or on several hosts.

``schema`` / ``loader`` / ``params``: the file and its checks; ``plan``: process groups, start
order and endpoints; ``certs``, ``acl``, ``zenoh_config``, ``runconfig``: security and the Zenoh /
o2ca2 configuration of every process; ``router_process``: a host's router; ``supervisor`` and
``logs``: child processes and their output; ``probe``: readiness through the name server;
``launcher``: ``o2ca2 launch``; ``doctor`` and ``hostcheck``: ``o2ca2 doctor``; ``commands``: the
CLI. See docs/deployment.md.
"""
