from setuptools import find_packages, setup

package_name = 'bifr_model'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={package_name: ['config/*.yaml']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools', 'numpy', 'scipy', 'pyyaml'],
    zip_safe=True,
    maintainer='bifr developers',
    maintainer_email='bifr@example.org',
    description='Numerics of the bifr thrust bench (pure numpy/scipy).',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'bifr_model = bifr_model.cli:main',
        ],
    },
)
