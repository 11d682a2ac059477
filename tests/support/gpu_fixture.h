#pragma once
// A Vulkan context with validation on for each GPU test; any validation error fails the test.
#include "vk/context.h"

#include <gtest/gtest.h>

#include <memory>

namespace bubble::testing {

class GpuTest : public ::testing::Test {
protected:
    void SetUp() override {
        vk::ContextOptions options;
        options.validate = true;
        context_ = std::make_unique<vk::Context>(options);
    }
    void TearDown() override {
        context_->waitIdle();
        EXPECT_EQ(context_->validationErrorCount(), 0u)
            << "last validation message: " << context_->lastValidationMessage();
        context_.reset();
    }
    vk::Context& context() { return *context_; }

private:
    std::unique_ptr<vk::Context> context_;
};

} // namespace bubble::testing
