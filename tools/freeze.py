"""Print `name==version` for every distribution pip installed into this interpreter.

`pip freeze` also lists the metadata of packages that the ROS 2 wheels carry inside
them (rclpy, action_msgs, ...); those are no distributions of their own on PyPI, and a
requirements file naming them cannot install. Only what pip installed itself is kept.
"""

from importlib import metadata

for dist in sorted(metadata.distributions(), key=lambda d: d.metadata['Name'].lower()):
    installer = (dist.read_text('INSTALLER') or '').strip()
    name = dist.metadata['Name']
    if installer == 'pip' and name.lower() not in ('pip', 'wheel'):
        print(f'{name}=={dist.version}')
