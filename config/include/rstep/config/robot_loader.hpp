// Loads a robot description from YAML (being written).
#pragma once
