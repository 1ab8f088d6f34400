"""rosbag2_py._storage: where rosbag2_py's storage classes live (the reading tutorial imports them from here)."""

from graphsim.compat.rosbag2_py import (
    BagMetadata,
    ConverterOptions,
    StorageFilter,
    StorageOptions,
    TopicInformation,
    TopicMetadata,
)

__all__ = ["BagMetadata", "ConverterOptions", "StorageFilter", "StorageOptions", "TopicInformation", "TopicMetadata"]
