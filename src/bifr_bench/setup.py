from glob import glob

from setuptools import find_packages, setup

package_name = 'bifr_bench'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/launch', glob('launch/*.xml')),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
        ('share/' + package_name + '/examples', glob('examples/*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='bifr developers',
    maintainer_email='bifr@example.org',
    description='rclpy nodes, launch files and tools of the bifr thrust bench.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'msg_probe = bifr_bench.entry:msg_probe',
            'bifr = bifr_bench.entry:bifr',
            'bench_sim = bifr_bench.entry:bench_sim',
            'load_cell = bifr_bench.entry:load_cell',
            'pendulum = bifr_bench.entry:pendulum',
            'mocap = bifr_bench.entry:mocap',
            'stroboscope = bifr_bench.entry:stroboscope',
            'estimator = bifr_bench.entry:estimator',
            'model = bifr_bench.entry:model',
        ],
    },
)
