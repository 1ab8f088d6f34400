from setuptools import setup

package_name = "demo_py"

setup(
    name=package_name,
    version="0.0.1",
    packages=[package_name],
    entry_points={
        "console_scripts": [
            "talker = demo_py.talker:main",
            "listener = demo_py.listener:main",
            "one_shot = demo_py.one_shot:main",
        ],
    },
)
