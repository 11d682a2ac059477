#pragma once
// A Vulkan context with validation on for each GPU test; any validation error fails the test.
// The tests run on lavapipe unless BUBBLE_TEST_DEVICE names another device (a substring of its
// name, or its index in `bubble info`), so a machine with a GPU tests what CI tests by default.
#include "vk/context.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>

namespace bubble::testing {

class GpuTest : public ::testing::Test {
protected:
    void SetUp() override { makeContext(""); }
    void TearDown() override {
        context_->waitIdle();
        EXPECT_EQ(context_->validationErrorCount(), 0u)
            << "last validation message: " << context_->lastValidationMessage();
        context_.reset();
    }
    vk::Context& context() { return *context_; }
    // The context again, with the device profile of that name (vk/device_profile.h; empty: the
    // device type's), after the last one's validation check.
    void useProfile(const std::string& profile) {
        TearDown();
        makeContext(profile);
    }

private:
    void makeContext(const std::string& profile) {
        vk::ContextOptions options;
        options.validate = true;
        const char* device = std::getenv("BUBBLE_TEST_DEVICE");
        options.device = device && *device ? device : "llvmpipe";
        options.device_source = "BUBBLE_TEST_DEVICE";
        options.profile = profile;
        context_ = std::make_unique<vk::Context>(options);
    }
    std::unique_ptr<vk::Context> context_;
};

} // namespace bubble::testing
