import os
from glob import glob

from setuptools import find_packages, setup

package_name = "riser_monitor"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test", "tests"]),
    package_data={package_name: ["data/maps/*.nc", "data/*.yaml", "data/spectra/*.txt",
                                "dashboard/page.html"]},
    include_package_data=True,
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        (os.path.join("share", package_name, "config"), glob("config/*.yaml")),
        (os.path.join("share", package_name, "foxglove"), glob("foxglove/*.json")),
        # ros2 launch riser_monitor <file> (issue 14)
        (os.path.join("share", package_name, "launch"), glob("launch/*.launch.py")),
        # SROS2 policy and the sros2 schema it is validated against (issue 14, docs/security.md)
        (os.path.join("share", package_name, "security"), glob("security/*.xml")),
        (os.path.join("share", package_name, "security", "profiles"), glob("security/profiles/*.xml")),
        (os.path.join("share", package_name, "security", "schema"), glob("security/schema/*")),
    ],
    install_requires=["setuptools"],
    # colcon test: its pytest step runs for packages naming pytest as their test extra; test/ links
    # to the suite in tests/ (./riser test runs the same files)
    extras_require={"test": ["pytest"]},
    zip_safe=False,
    maintainer="Riser monitor developers",
    maintainer_email="riser-monitor@example.com",
    description="Real-time stability monitor for deep-water top-tensioned risers under platform heave.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "monitor = riser_monitor.entry:monitor",
            "analysis = riser_monitor.entry:analysis",
            "heave_estimator = riser_monitor.entry:heave_estimator",
            "stability = riser_monitor.entry:stability",
            "simulator = riser_monitor.entry:simulator",
            "alarm = riser_monitor.entry:alarm",
            "synthetic_heave = riser_monitor.entry:synthetic_heave",
            "record = riser_monitor.entry:record",
            "replay = riser_monitor.entry:replay",
            "dashboard = riser_monitor.entry:dashboard",
        ],
    },
)
